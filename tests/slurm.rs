//! A real Slurm: a one-node cluster started here (munge, slurmctld, slurmd with
//! a private config and ports), a job array of sweep shards submitted to it,
//! merged, and compared with the single-machine sweep of the same file, bit for
//! bit. Where Slurm is not installed or this is not root, the test says so and
//! passes without running: it is never faked. `scripts/test.sh` installs Slurm
//! on a Debian machine as root.

mod scratch;
use scratch::scratch;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const SPEC: &str = r#"
name = "slurm-tiny"
mode = "amc"
duration_s = 5.0
hs_m = [1.0, 2.5]
tp_s = [8.0]
heading_deg = [180.0]
seeds = [1, 2]
[criteria]
max_tip_excursion_m = 0.10
"#;

fn found(cmd: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {cmd}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

fn sh(cmd: &str) -> (bool, String) {
    match Command::new("sh").args(["-c", cmd]).output() {
        Ok(o) => (
            o.status.success(),
            format!(
                "{}{}",
                String::from_utf8_lossy(&o.stdout),
                String::from_utf8_lossy(&o.stderr)
            ),
        ),
        Err(e) => (false, e.to_string()),
    }
}

/// Stops what this test started, whatever happens.
struct Daemons {
    pid_files: Vec<PathBuf>,
}

impl Drop for Daemons {
    fn drop(&mut self) {
        for p in &self.pid_files {
            if let Ok(pid) = std::fs::read_to_string(p) {
                let _ = Command::new("kill").arg(pid.trim()).status();
            }
        }
    }
}

fn wait_for(what: &str, limit: Duration, mut ok: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        if ok() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(250));
    }
    eprintln!("slurm test: timed out waiting for {what}");
    false
}

fn config(dir: &Path, host: &str) -> String {
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    let d = dir.display();
    format!(
        "ClusterName=gangway-test\nSlurmctldHost={host}\nSlurmUser=root\nAuthType=auth/munge\n\
         SlurmctldPort=16817\nSlurmdPort=16818\n\
         StateSaveLocation={d}/state\nSlurmdSpoolDir={d}/spool\n\
         SlurmctldPidFile={d}/slurmctld.pid\nSlurmdPidFile={d}/slurmd.pid\n\
         SlurmctldLogFile={d}/slurmctld.log\nSlurmdLogFile={d}/slurmd.log\n\
         ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nSchedulerType=sched/backfill\n\
         SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\nReturnToService=2\n\
         NodeName={host} CPUs={cpus} State=UNKNOWN\n\
         PartitionName=debug Nodes={host} Default=YES MaxTime=INFINITE State=UP\n"
    )
}

#[test]
#[ignore = "needs Slurm (slurm-wlm, munge) and root: scripts/test.sh runs it where they are, and fails in CI where they are not"]
fn a_slurm_job_array_gives_the_single_machine_report() {
    let missing: Vec<&str> = ["sbatch", "slurmctld", "slurmd", "munged", "sinfo"]
        .into_iter()
        .filter(|c| !found(c))
        .collect();
    assert!(
        missing.is_empty(),
        "the Slurm test needs {} (scripts/test.sh installs slurm-wlm and munge as root)",
        missing.join(", ")
    );
    assert!(
        sh("test \"$(id -u)\" = 0").0,
        "starting slurmctld and slurmd needs root"
    );
    let dir = scratch("slurm");
    for sub in ["state", "spool", "out"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
    }
    let host = sh("hostname -s").1.trim().to_string();
    let conf = dir.join("slurm.conf");
    std::fs::write(&conf, config(&dir, &host)).unwrap();
    let mut daemons = Daemons { pid_files: vec![] };
    // munge: reuse a running one, else start it (with a key)
    if !sh("munge -n | unmunge >/dev/null 2>&1").0 {
        let (ok, log) = sh(
            "mkdir -p /run/munge /var/log/munge /var/lib/munge && \
             ( test -s /etc/munge/munge.key || (dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null && chown munge /etc/munge/munge.key && chmod 0400 /etc/munge/munge.key) ) && \
             chown -R munge /run/munge /var/log/munge /var/lib/munge 2>/dev/null; \
             /usr/sbin/munged --force",
        );
        assert!(ok, "munged did not start: {log}");
        daemons.pid_files.push(PathBuf::from("/run/munge/munged.pid"));
    }
    daemons.pid_files.push(dir.join("slurmd.pid"));
    daemons.pid_files.push(dir.join("slurmctld.pid"));
    let env = format!("SLURM_CONF={}", conf.display());
    let (ok, log) = sh(&format!("{env} /usr/sbin/slurmctld && {env} /usr/sbin/slurmd"));
    assert!(ok, "slurm daemons did not start: {log}");
    assert!(
        wait_for("the node to be idle", Duration::from_secs(30), || sh(&format!(
            "{env} sinfo -h -o %t"
        ))
        .1
        .contains("idle")),
        "{}",
        std::fs::read_to_string(dir.join("slurmctld.log")).unwrap_or_default()
    );

    // the same sweep on this machine, in-process
    let spec_path = dir.join("tiny.toml");
    std::fs::write(&spec_path, SPEC).unwrap();
    let spec = gangway_sim::drive::sweep::SweepSpec::from_toml(SPEC, "tiny.toml").unwrap();
    let local = dir.join("local");
    let opts = gangway_sim::drive::sweep::SweepOptions {
        out_dir: local.clone(),
        jobs: Some(1),
        shard: gangway_sim::drive::sweep::Shard::WHOLE,
        scene: Default::default(),
        progress: false,
        early_stop: true,
    };
    gangway_sim::drive::sweep::run(&spec, SPEC, &opts, &std::sync::atomic::AtomicBool::new(false)).unwrap();

    // a job array of 3 shards through sbatch, the shard taken from the environment
    let bin = env!("CARGO_BIN_EXE_gangway-sim");
    let out = dir.join("out");
    let wrap = format!(
        "{bin} sweep {} --out {}/shard-$SLURM_ARRAY_TASK_ID --jobs 1",
        spec_path.display(),
        out.display()
    );
    let submit = Command::new("sbatch")
        .env("SLURM_CONF", &conf)
        .args(["--wait", "--array=0-2", "--cpus-per-task=1"])
        .arg(format!("--output={}/task_%a.txt", out.display()))
        .arg("--wrap")
        .arg(&wrap)
        .output()
        .unwrap();
    let tasks: String = (0..3)
        .map(|k| std::fs::read_to_string(out.join(format!("task_{k}.txt"))).unwrap_or_default())
        .collect();
    assert!(
        submit.status.success(),
        "sbatch: {}{}\n{tasks}",
        String::from_utf8_lossy(&submit.stdout),
        String::from_utf8_lossy(&submit.stderr)
    );
    assert!(tasks.contains("shard 0/3") && tasks.contains("shard 2/3"), "{tasks}");
    let shards: Vec<PathBuf> = (0..3).map(|k| out.join(format!("shard-{k}"))).collect();
    let merged = dir.join("merged");
    gangway_sim::drive::sweep::merge(&shards, &merged).unwrap();
    for f in ["operability.csv", "operability.json", "operability.png"] {
        assert_eq!(
            std::fs::read(local.join(f)).unwrap(),
            std::fs::read(merged.join(f)).unwrap(),
            "{f}: the Slurm array's merged report differs from the single-machine one"
        );
    }
    drop(daemons);
}
