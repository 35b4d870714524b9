//! The vessel from its files: the built-in BEM table, the same vessel written
//! as a WAMIT `.4` file and as an OrcaFlex-style table, a regular wave's
//! response against the RAOs, and bad files.

use gangway_sim::plant::vessel::ship::Ship;
use gangway_sim::plant::vessel::*;
use nalgebra::{Complex, Point3, Vector3};
use std::f64::consts::TAU;
use std::path::PathBuf;

/// The built-in RAO file as it is: about the centre of gravity, phases at
/// the ship axes' origin.
fn bem_table() -> RaoTable {
    RaoTable::from_toml(SOV_RAO_TOML, "assets/vessel/rao.toml").unwrap()
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gangway-vessel-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The table as WAMIT writes a `.4` file: rotations times ULEN, periods,
/// the phase a lead (WAMIT's e^{iωt}, as the simulator's).
fn as_wamit(t: &RaoTable, ulen_m: f64) -> String {
    let (omegas, headings) = t.grid();
    let mut s = String::new();
    // WAMIT writes the zero- and infinite-frequency limits too: skipped on reading
    s += &format!(
        "{:14.6e} {:14.6e} {:5} {:14.6e} {:14.6e} {:14.6e} {:14.6e}\n",
        -1.0, 0.0, 3, 1.0, 0.0, 1.0, 0.0
    );
    for (iw, w) in omegas.iter().enumerate() {
        for (ih, h) in headings.iter().enumerate() {
            for j in 0..6 {
                let v = t.value(j, ih, iw) * if j >= 3 { ulen_m } else { 1.0 };
                s += &format!(
                    "{:.17e} {:.17e} {} {:.17e} {:.17e} {:.17e} {:.17e}\n",
                    TAU / w,
                    h,
                    j + 1,
                    v.norm(),
                    v.arg().to_degrees(),
                    v.re,
                    v.im
                );
            }
        }
    }
    s
}

/// The table as an OrcaFlex-style text: a block per heading, columns in
/// OrcaFlex's order, amplitudes in m/m and deg/m, phases lagging in deg.
fn as_orcaflex(t: &RaoTable) -> String {
    let (omegas, headings) = t.grid();
    let mut s = String::from("# displacement RAOs, per unit wave amplitude\n");
    for (ih, h) in headings.iter().enumerate() {
        s += &format!("HEADING {h}\nWP XA XP YA YP ZA ZP RXA RXP RYA RYP RZA RZP\n");
        // longest period first, as OrcaFlex lists them
        for (iw, w) in omegas.iter().enumerate().rev() {
            s += &format!("{:.17e}", TAU / w);
            for j in 0..6 {
                let v = t.value(j, ih, iw);
                let scale = if j >= 3 { 1f64.to_degrees() } else { 1.0 };
                s += &format!(" {:.17e} {:.17e}", v.norm() * scale, -v.arg().to_degrees());
            }
            s += "\n";
        }
    }
    s
}

#[test]
fn the_built_in_sov_is_named_by_its_format_alone() {
    let mut c = IrregularConfig::new(2.0, 8.0);
    c.rao = Some(RaoFileConfig::sov());
    let a = IrregularSea::from_config(&c).unwrap();
    let b = IrregularSea::new(&c, &RaoTable::sov()).unwrap();
    for i in 0..100 {
        let t = i as f64 * 1.7;
        assert_eq!(a.state(t).dof, b.state(t).dof);
    }
    // and it differs from the default sea's table
    let d = IrregularSea::new(&c, &RaoTable::builtin()).unwrap();
    assert_ne!(a.state(50.0).dof, d.state(50.0).dof);
    c.rao.as_mut().unwrap().pedestal_m = Some([0.0; 3]);
    let e = IrregularSea::from_config(&c).err().unwrap().to_string();
    assert!(
        e.contains("vessel.rao.format") && e.contains("takes no file, pedestal_m"),
        "{e}"
    );
    c.rao = Some(RaoFileConfig {
        ulen_m: Some(76.0),
        ..RaoFileConfig::sov()
    });
    let e = IrregularSea::from_config(&c).err().unwrap().to_string();
    assert!(e.contains("vessel.rao.format") && e.contains("ulen_m"), "{e}");
}

fn sea_on(table: &RaoTable) -> IrregularSea {
    let mut c = IrregularConfig::new(2.5, 8.0);
    c.heading_deg = 150.0;
    IrregularSea::new(&c, table).unwrap()
}

#[test]
fn a_wamit_file_and_an_orcaflex_table_give_the_vessel_motion_of_its_own_table() {
    let ship = Ship::builtin();
    let cog = ship.spec.centre_of_gravity_m;
    let pedestal = ship.spec.pedestal_m;
    let want = sea_on(&RaoTable::sov());
    let raw = bem_table();
    let ulen = 76.0;
    let files = [
        (RaoFormat::Wamit, "sov.4", as_wamit(&raw, ulen), Some(ulen), Some(cog)),
        (RaoFormat::Orcaflex, "sov.txt", as_orcaflex(&raw), None, Some(cog)),
        (RaoFormat::Table, "sov.toml", SOV_RAO_TOML.to_string(), None, None),
    ];
    for (format, name, text, ulen_m, reference_point_m) in files {
        let config = RaoFileConfig {
            format,
            file: Some(temp_file(name, &text)),
            ulen_m,
            reference_point_m,
            phase_origin_m: reference_point_m.map(|_| [0.0, 0.0]),
            pedestal_m: Some(pedestal),
        };
        let got = sea_on(&config.load().unwrap());
        // every DOF within 1e-6 of its largest excursion over ten minutes
        let mut peak = [0.0f64; 6];
        let mut worst = [0.0f64; 6];
        for i in 0..6000 {
            let t = i as f64 * 0.1;
            let (a, b) = (want.state(t).dof, got.state(t).dof);
            for j in 0..6 {
                peak[j] = peak[j].max(a[j].abs());
                worst[j] = worst[j].max((a[j] - b[j]).abs());
            }
        }
        for j in 0..6 {
            assert!(peak[j] > 1e-3, "{name}: DOF {j} hardly moves ({})", peak[j]);
            assert!(
                worst[j] <= 1e-6 * peak[j],
                "{name}: DOF {j} differs by {} of {}",
                worst[j],
                peak[j]
            );
        }
    }
}

/// Amplitude and phase of `x` at ω: the complex X with x ≈ Re(X e^{iωt}),
/// by least squares over whole periods.
fn phasor(samples: &[(f64, f64)], omega: f64) -> Complex<f64> {
    let (mut cc, mut ss, mut cs, mut xc, mut xs) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (t, x) in samples {
        let (s, c) = (omega * t).sin_cos();
        cc += c * c;
        ss += s * s;
        cs += c * s;
        xc += x * c;
        xs += x * s;
    }
    let det = cc * ss - cs * cs;
    let (a, b) = ((xc * ss - xs * cs) / det, (xs * cc - xc * cs) / det);
    Complex::new(a, -b)
}

#[test]
fn a_regular_wave_moves_the_centre_of_gravity_as_the_bem_raos_say() {
    // The pedestal moves as the simulator's RAOs (about the pedestal) say; the
    // centre of gravity is found from the pedestal's pose, and its motion
    // against the wave at the file's phase origin must be the file's own RAOs
    // (about the centre of gravity), in amplitude within 1 % and in phase
    // within 1°. A small wave keeps the exact pose within the linear theory.
    let ship = Ship::builtin();
    let cog = ship.spec.centre_of_gravity_m;
    let pedestal = ship.spec.pedestal_m;
    let cog_in_base = Vector3::new(cog[0] - pedestal[0], cog[1] - pedestal[1], cog[2] - pedestal[2]);
    let origin_in_world = [-pedestal[0], -pedestal[1]];
    let raw = bem_table();
    let (omegas, headings) = raw.grid();
    let a = 0.01;
    for (ih, ip) in [(12usize, 11usize), (12, 13), (9, 8), (6, 8), (3, 15)] {
        let (heading, omega) = (headings[ih], omegas[ip]);
        let sea = IrregularSea::regular_wave(a, omega, heading, &RaoTable::sov());
        let period = TAU / omega;
        let times: Vec<f64> = (0..4000).map(|i| i as f64 * 10.0 * period / 4000.0).collect();
        let wave: Vec<(f64, f64)> = times
            .iter()
            .map(|t| (*t, sea.wave_elevation_m(*t, origin_in_world[0], origin_in_world[1])))
            .collect();
        let eta = phasor(&wave, omega);
        assert!((eta.norm() - a).abs() < 1e-9 * a);
        let mut motion: [Vec<(f64, f64)>; 6] = Default::default();
        for t in &times {
            let s = sea.state(*t);
            let p = s.world_from_vessel * Point3::from(cog_in_base) - cog_in_base;
            let d = [p.x, p.y, p.z, s.dof[3], s.dof[4], s.dof[5]];
            for j in 0..6 {
                motion[j].push((*t, d[j]));
            }
        }
        for j in 0..6 {
            let want = raw.value(j, ih, ip);
            let got = phasor(&motion[j], omega) / eta;
            let scale = if j >= 3 { 1f64.to_degrees() } else { 1.0 };
            if want.norm() * scale < 1e-3 {
                continue; // a DOF this wave hardly moves: its phase means nothing
            }
            let amp = got.norm() / want.norm() - 1.0;
            let phase = (got / want).arg().to_degrees();
            assert!(
                amp.abs() < 0.01 && phase.abs() < 1.0,
                "heading {heading}, ω {omega}: {} {:.5} at {:.2}° against the file's {:.5} at {:.2}°",
                DOF_NAMES[j],
                got.norm() * scale,
                got.arg().to_degrees(),
                want.norm() * scale,
                want.arg().to_degrees(),
            );
        }
    }
}

#[test]
fn in_head_seas_heave_and_pitch_keep_the_bem_s_phases() {
    // Long waves: the hull follows the surface (heave in phase with the crest)
    // and its slope (pitch a quarter period behind, bow down as the crest
    // comes); at Tp 10 s the BEM's heave leads the wave by a few degrees and
    // pitch lags by about 100°.
    let raw = bem_table();
    let [heave, pitch] = [2, 4].map(|j| raw.at(0.15, 180.0)[j]);
    assert!(heave.arg().to_degrees().abs() < 5.0, "{heave}");
    assert!((pitch.arg().to_degrees() + 90.0).abs() < 5.0, "{pitch}");
    let [heave, pitch] = [2, 4].map(|j| raw.at(TAU / 10.0, 180.0)[j]);
    eprintln!(
        "Tp 10 s head seas: heave {:.3} m/m at {:.1}°, pitch {:.3} deg/m at {:.1}°",
        heave.norm(),
        heave.arg().to_degrees(),
        pitch.norm().to_degrees(),
        pitch.arg().to_degrees()
    );
    assert!(heave.arg().to_degrees().abs() < 20.0 && (pitch.arg().to_degrees() + 100.0).abs() < 20.0);
}

fn load_err(format: RaoFormat, text: &str, ulen_m: Option<f64>) -> String {
    RaoFileConfig {
        format,
        file: Some(PathBuf::from("x")),
        ulen_m,
        reference_point_m: Some([0.0; 3]),
        phase_origin_m: None,
        pedestal_m: Some([36.0, 0.0, 4.0]),
    }
    .parse(text, "sov.in")
    .unwrap_err()
    .to_string()
}

#[test]
fn bad_rao_files_name_the_line_and_the_field() {
    let good = as_wamit(&bem_table(), 76.0);
    let second = good.lines().nth(1).unwrap().to_string();
    let fields: Vec<&str> = second.split_whitespace().collect();
    let with = |k: usize, v: &str| {
        let mut f = fields.clone();
        f[k] = v;
        format!("\n{}", f.join(" "))
    };
    let cases = [
        (format!("\n{}", fields[..6].join(" ")), "line 2: want 7 fields"),
        (with(2, "7"), "line 2: field 3 (mode): 7 is not a mode 1 to 6"),
        (with(5, "1.0x"), "line 2: field 6 (real part): \"1.0x\" is not a number"),
        (
            format!("\n{second}\n{second}"),
            "line 3: mode 1 at this period and heading is given twice",
        ),
        (second.clone(), "sway: no mode at heading 0 deg and period"),
    ];
    for (text, want) in cases {
        let e = load_err(RaoFormat::Wamit, &text, Some(76.0));
        assert!(e.starts_with("sov.in: ") && e.contains(want), "{e}\nwant {want}");
    }
    let orca = as_orcaflex(&bem_table());
    let cases = [
        (
            orca.replacen("RZA RZP", "RZA", 1),
            "line 3: the header has no RZA and RZP columns",
        ),
        (
            orca.replacen("HEADING 0\n", "", 1),
            "line 2: a header before any `HEADING <deg>` line",
        ),
        (
            orca.replacen("WP XA", "PERIOD XA", 1),
            "line 3: field 1: \"PERIOD\" is not WP, WFR or WFH",
        ),
        (
            orca.replacen("HEADING 15", "HEADING 400", 1),
            "field 2 (heading): 400 deg is outside [0, 360]",
        ),
    ];
    for (text, want) in cases {
        let e = load_err(RaoFormat::Orcaflex, &text, None);
        assert!(e.starts_with("sov.in: ") && e.contains(want), "{e}\nwant {want}");
    }
    let e = load_err(RaoFormat::Orcaflex, &orca, Some(1.0));
    assert!(e.contains("ulen_m: is given for a WAMIT file, and only for one"), "{e}");
}

#[test]
fn a_sea_the_file_does_not_hold_is_refused_and_says_why() {
    // head seas only, 90 to 180 deg: beam and head seas load, following seas refused
    let raw = bem_table();
    let text = as_orcaflex(&raw);
    let head_half: String = text
        .split("HEADING ")
        .skip(1)
        .filter(|b| b.split_whitespace().next().unwrap().parse::<f64>().unwrap() >= 90.0)
        .map(|b| format!("HEADING {b}"))
        .collect();
    let config = |heading_deg: f64, tp_s: f64| {
        let mut c = IrregularConfig::new(2.0, tp_s);
        c.heading_deg = heading_deg;
        c.rao = Some(RaoFileConfig {
            format: RaoFormat::Orcaflex,
            file: Some(temp_file("head.txt", &head_half)),
            ulen_m: None,
            reference_point_m: Some(Ship::builtin().spec.centre_of_gravity_m),
            phase_origin_m: Some([0.0, 0.0]),
            pedestal_m: Some(Ship::builtin().spec.pedestal_m),
        });
        c
    };
    assert!(IrregularSea::from_config(&config(180.0, 8.0)).is_ok());
    // the default sea's table serves every sea the limits allow, as it always
    // has: Tp 2 s peaks above its 3 rad/s and takes its end values
    assert!(IrregularSea::from_config(&IrregularConfig::new(1.0, 2.0)).is_ok());
    let e = IrregularSea::from_config(&config(30.0, 8.0)).err().unwrap().to_string();
    assert!(
        e.contains("heading 30 deg lies outside the table's headings 90 to 180 deg: refused"),
        "{e}"
    );
    // the table's periods run from 3.14 s to 62.8 s
    let e = IrregularSea::from_config(&config(180.0, 3.0))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("peak period 3.00 s lies outside the table's periods 3.14 to 62.83 s: refused"),
        "{e}"
    );
}
