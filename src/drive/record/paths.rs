//! Where recordings go: a file name per session, stamped in UTC.

use std::path::{Path, PathBuf};

/// `YYYYMMDD-HHMMSS` (UTC) of `t`, for a recording's file name.
pub fn utc_stamp(t: std::time::SystemTime) -> String {
    let secs = t.duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // civil date from days since 1970-01-01 (H. Hinnant's algorithm)
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}{m:02}{d:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// Where the window records a session of `scenario` started at `t`: a file
/// not there yet (a second session in the same second, a reset or a
/// take-over, gets `-2`, `-3`, …, instead of truncating the first).
pub fn default_path(dir: &Path, scenario: &str, t: std::time::SystemTime) -> PathBuf {
    let safe: String = scenario
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let stem = format!("{}-{safe}", utc_stamp(t));
    let mut path = dir.join(format!("{stem}.jsonl"));
    let mut k = 2;
    while path.exists() {
        path = dir.join(format!("{stem}-{k}.jsonl"));
        k += 1;
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn stamps_are_civil_utc_dates() {
        let t = |s: u64| std::time::UNIX_EPOCH + Duration::from_secs(s);
        assert_eq!(utc_stamp(t(0)), "19700101-000000");
        assert_eq!(utc_stamp(t(951_782_400)), "20000229-000000", "a leap day");
        assert_eq!(utc_stamp(t(1_797_338_096)), "20261215-123456");
        assert_eq!(
            default_path(Path::new("recordings"), "my test/1", t(0)),
            Path::new("recordings/19700101-000000-my_test_1.jsonl")
        );
    }

    #[test]
    fn a_second_session_in_the_same_second_gets_its_own_file() {
        let scratch = tempfile::Builder::new().prefix("gangway-paths-").tempdir().unwrap();
        let dir = scratch.path();
        let t = std::time::UNIX_EPOCH;
        let first = default_path(dir, "demo", t);
        std::fs::write(&first, "").unwrap();
        let second = default_path(dir, "demo", t);
        assert_eq!(second, dir.join("19700101-000000-demo-2.jsonl"));
        std::fs::write(&second, "").unwrap();
        assert_eq!(default_path(dir, "demo", t), dir.join("19700101-000000-demo-3.jsonl"));
    }
}
