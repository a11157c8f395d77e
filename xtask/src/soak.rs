//! Memory checks: every packaged FMU under Valgrind memcheck, instantiate →
//! run → save/restore state → free, repeated, then the same natively, where the resident
//! memory after the last run must equal that after the first (allocator slack aside).
//! `cargo xtask test` runs a small count; `cargo xtask soak` the full 1,000 runs of 10 s
//! per FMU.

use crate::package::{root, target_dir};
use std::process::Command;

/// Make sure valgrind is there (Debian package `valgrind`; installed with apt when missing).
pub(crate) fn ensure_valgrind() -> Result<(), String> {
    let have = Command::new("valgrind")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if have {
        return Ok(());
    }
    println!("valgrind missing: installing the Debian package");
    let ok = Command::new("apt-get")
        .args(["install", "-y", "-q", "valgrind"])
        .env("DEBIAN_FRONTEND", "noninteractive")
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        Ok(())
    } else {
        Err("valgrind is not installed and `apt-get install valgrind` failed".into())
    }
}

/// Run the soak driver under memcheck for every packaged FMU.
pub fn memcheck(count: usize, seconds: f64) -> Result<(), String> {
    ensure_valgrind()?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let st = Command::new(cargo)
        .current_dir(root())
        .args([
            "build",
            "--release",
            "--quiet",
            "-p",
            "tests",
            "--bin",
            "fmu-soak",
        ])
        .status()
        .map_err(|e| e.to_string())?;
    if !st.success() {
        return Err("building fmu-soak failed".into());
    }
    let driver = target_dir().join("release").join("fmu-soak");
    let mut fmus: Vec<_> = std::fs::read_dir(target_dir().join("fmu"))
        .map_err(|e| e.to_string())?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "fmu"))
        .collect();
    fmus.sort();
    for fmu in fmus {
        let out = Command::new("valgrind")
            .args([
                "--leak-check=full",
                "--show-leak-kinds=definite,indirect",
                "--errors-for-leak-kinds=definite,indirect",
                "--error-exitcode=99",
                "-q",
            ])
            .arg(&driver)
            .arg(&fmu)
            .arg(count.to_string())
            .arg(seconds.to_string())
            .output()
            .map_err(|e| format!("valgrind: {e} (install the Debian package valgrind)"))?;
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        if !out.status.success() {
            return Err(format!("memcheck failed for {}:\n{text}", fmu.display()));
        }
        println!("memcheck clean: {}", text.trim());
        // Under Valgrind the RSS holds its shadow memory and the queue of freed blocks it
        // keeps to catch use-after-free, so the growth per instance is measured natively.
        let native = Command::new(&driver)
            .arg(&fmu)
            .arg(count.to_string())
            .arg(seconds.to_string())
            .output()
            .map_err(|e| format!("fmu-soak: {e}"))?;
        let text = String::from_utf8_lossy(&native.stdout).trim().to_string();
        if !native.status.success() {
            return Err(format!(
                "native soak failed for {}:\n{text}{}",
                fmu.display(),
                String::from_utf8_lossy(&native.stderr)
            ));
        }
        let (first, half, last) =
            rss_figures(&text).ok_or_else(|| format!("fmu-soak printed no RSS figures: {text}"))?;
        if last > first + RSS_SLACK_KIB || last > half + RSS_SECOND_HALF_KIB {
            return Err(format!(
                "memory grows with the instance count for {}: {text} (allowed: {RSS_SLACK_KIB} KiB of allocator slack, {RSS_SECOND_HALF_KIB} KiB over the second half of the runs)",
                fmu.display()
            ));
        }
        println!("native RSS flat: {text}");
    }
    Ok(())
}

/// Allocator slack allowed between the RSS after the first and after the last native run
/// (KiB): glibc keeps freed chunks mapped, so the high-water mark settles over the first
/// runs (about 200 KiB for the Airframe, whether 100 or 3,000 runs follow).
const RSS_SLACK_KIB: u64 = 1024;

/// Growth allowed over the second half of the native runs (KiB), when the allocator has
/// settled: at the soak's 1,000 runs a leak of 256 bytes per instance exceeds it.
const RSS_SECOND_HALF_KIB: u64 = 128;

/// (RSS after the first run, after half the runs, after all runs) in KiB from the soak
/// driver's line `…, RSS after first run A KiB, after half B KiB, after all C KiB`.
fn rss_figures(line: &str) -> Option<(u64, u64, u64)> {
    let after = |key: &str| -> Option<u64> {
        let rest = &line[line.find(key)? + key.len()..];
        rest.split_whitespace().next()?.parse().ok()
    };
    let f = (
        after("after first run ")?,
        after("after half ")?,
        after("after all ")?,
    );
    // The driver prints 0 when it cannot read /proc/self/status: no figure, not a pass.
    (f.0 > 0 && f.1 > 0 && f.2 > 0).then_some(f)
}

/// Long run: the gate-to-gate `city-pair` mission `n` times back to back in this process, on
/// one `Simulation` (each run resets the four instances): every run's series must equal the
/// first bit for bit, and the resident memory must not grow from the second run on (4 MB of
/// allocator slack allowed). Part of `cargo xtask soak`; `tests/tests/determinism.rs` does
/// the same with the rejected take-off in `cargo xtask test`.
pub fn missions(n: usize) -> Result<(), String> {
    let path = crate::run::scenario_path("city-pair");
    let sc = master::Scenario::load(&path).map_err(|e| e.to_string())?;
    let base = target_dir().join("master-work").join("soak-missions");
    let mut sim = master::Simulation::new(&sc, base.join("work")).map_err(|e| e.to_string())?;
    let opts = master::RunOptions {
        progress: Some(false),
        ..Default::default()
    };
    let out = base.join("out");
    let first = sim.run(&out, &opts).map_err(|e| e.to_string())?;
    let rss = || -> u64 {
        std::fs::read_to_string("/proc/self/status")
            .unwrap_or_default()
            .lines()
            .find_map(|l| l.strip_prefix("VmRSS:"))
            .and_then(|v| v.split_whitespace().next()?.parse().ok())
            .unwrap_or(0)
    };
    println!(
        "mission 1/{n}: {:?} after {:.1} s simulated, {:.1} s wall, RSS {} kB",
        first.status,
        first.sim_time_s,
        first.wall_time_s,
        rss()
    );
    let mut rss_2 = 0;
    for k in 2..=n {
        let r = sim
            .run(&out, &opts)
            .map_err(|e| format!("mission {k}: {e}"))?;
        let same = r.series.time.len() == first.series.time.len()
            && r.series.data.len() == first.series.data.len()
            && r.series
                .time
                .iter()
                .zip(&first.series.time)
                .chain(r.series.data.iter().zip(&first.series.data))
                .all(|(a, b)| a.to_bits() == b.to_bits());
        let now = rss();
        if k == 2 {
            rss_2 = now;
        }
        println!(
            "mission {k}/{n}: {} rows, identical: {same}, {:.1} s wall, RSS {now} kB",
            r.series.time.len(),
            r.wall_time_s
        );
        if !same {
            return Err(format!("mission {k} differs from mission 1"));
        }
        if now > rss_2 + 4096 {
            return Err(format!(
                "memory grew from {rss_2} kB (mission 2) to {now} kB (mission {k})"
            ));
        }
    }
    println!("{n} city-pair missions: bit-identical, RSS flat at {rss_2} kB");
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn rss_figures_read_the_driver_line() {
        let l = "target/fmu/Gain.fmu: 1000 runs of 10 s, RSS after first run 2840 KiB, after half 2900 KiB, after all 2904 KiB";
        assert_eq!(super::rss_figures(l), Some((2840, 2900, 2904)));
        assert_eq!(super::rss_figures("no figures"), None);
        let unread =
            "x.fmu: 3 runs of 2 s, RSS after first run 0 KiB, after half 0 KiB, after all 0 KiB";
        assert_eq!(super::rss_figures(unread), None);
    }
}
