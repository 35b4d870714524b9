//! Prints the stiffest oil-column mode of the built-in scene and its step limit.
fn main() {
    let scene = gangway_sim::plant::scene::Scene::builtin(&gangway_sim::plant::vessel::VesselConfig::Still)
        .expect("built-in scene");
    println!("{:?}", scene.step_limit());
}
