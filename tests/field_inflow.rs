//! The rotor under a full wind field (`wind.kind = "field"` and `"turbsim"`) against the
//! hub-point series (`"hub"`): the same run where the field holds no spatial structure, the
//! same run on a field and on its .bts file, the blade-root moment's 2P and 3P energy that
//! rotational sampling adds (Jonkman & Buhl, FAST user guide; Kelley 1994, the peer result
//! of issue 14: 2–6× at 2P), and the scenario errors of a field that cannot serve the run.

mod common;

use common::check::{Worst, finite, zip};
use fowt::channels::Fixed;
use fowt::cpu::{self, CpuRunner, RunOptions};
use fowt::ensemble;
use fowt::ensemble::Prepared;
use fowt::model::wind::Wind;
use fowt::model::wind_field::{FieldGrid, WindField};
use fowt::output::{Record, Status};
use fowt::scenario::{self, Scenario, WindSource, study};
use rayon::prelude::*;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The default scenario with `overrides` (`--set` syntax).
fn oc3(overrides: &[&str]) -> Scenario {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    scenario::load(&root().join("scenarios/oc3_hywind.toml"), &o).expect("the scenario loads")
}

fn run(s: &Scenario, index: u64) -> Record {
    let out = cpu::run(
        s,
        &RunOptions {
            index,
            ..RunOptions::default()
        },
    );
    assert_eq!(out.status, Status::Ok, "the run ends well");
    out.record
}

/// A scratch folder of this test binary.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fowt-field-inflow-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

#[test]
fn a_field_uniform_in_space_and_time_is_the_hub_run() {
    // A steady 12 m/s without shear (12 is exact in the field's f32) over a platform the
    // waves move: every element of the field run samples exactly (12, 0, 0) wherever it is,
    // so each channel is the hub run's to rounding (bound 1e-9 relative to the channel's
    // range). A turbulent series cannot be compared so: the field advects it (frozen
    // turbulence, InflowWind's `t + (x₀ − x)/V`), so an element x metres downwind of the
    // origin sees it x/V later (≈ −0.4 s at the hub, 5 m upwind, and more as the platform
    // surges), while the hub series applies it everywhere at once.
    let s = oc3(&[
        "wind.speed=12.0",
        "wind.shear_exponent=0.0",
        "waves.kind=\"jonswap\"",
        "waves.hs=4.0",
        "waves.tp=10.0",
        "simulation.duration=30",
    ]);
    let hub = run(&s, 0);
    let mut p = Prepared::new(0, study::as_written(&s, 0), s.clone()).expect("prepared");
    let grid = FieldGrid {
        hub_height: s.rotor.apex.z,
        ..FieldGrid::nrel5mw(31.0)
    };
    p.scenario.wind.source = WindSource::Field(grid);
    p.wind = Wind::Field(Arc::new(uniform_field(&grid, 12.0)));
    let field = cpu::simulate(&p, false);
    assert_eq!(field.status, Status::Ok);
    compare_records(&field.record, &hub, 1e-9);
}

/// The field of `grid` holding (u, 0, 0) everywhere.
fn uniform_field(g: &FieldGrid, u: f32) -> WindField {
    let velocity = (0..g.nt * g.points()).flat_map(|_| [u, 0.0, 0.0]).collect();
    WindField {
        ny: g.ny,
        nz: g.nz,
        nt: g.nt,
        dy: g.dy(),
        dz: g.dz(),
        dt: g.dt,
        z_bottom: g.z_bottom(),
        hub_height: g.hub_height,
        mean_speed: f64::from(u),
        periodic: true,
        velocity,
    }
}

/// Every channel of `got` within `bound` of `want`, relative to the channel's range (its
/// largest magnitude where the range is 0).
fn compare_records(got: &Record, want: &Record, bound: f64) {
    assert_eq!(got.channels, want.channels, "channels");
    for (c, (g, w)) in zip("channels", &got.columns, &want.columns).enumerate() {
        let name = &want.channels[c].name;
        let lo = w.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let scale = finite(name, c, if hi > lo { hi - lo } else { hi.abs().max(1.0) });
        let mut worst = Worst::new(format!("{name}, relative to its range"));
        for (k, (a, b)) in zip(name, g, w).enumerate() {
            worst.compare(*a, *b, scale, k);
        }
        worst.assert_within(bound);
    }
}

/// `fowt wind` on the default scenario with `args`, writing `out`; it must succeed.
fn fowt_wind(args: &[&str], out: &Path) {
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_fowt"))
        .current_dir(root())
        .args(["wind", "scenarios/oc3_hywind.toml"])
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("the fowt binary runs");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "fowt wind {args:?}: {stderr}");
}

#[test]
fn a_bts_written_by_fowt_wind_is_the_field_run() {
    let dir = scratch("bts");
    let bts = dir.join("field.bts");
    let set = [
        "wind.ti=0.14",
        "simulation.duration=40",
        "wind.grid.points=7",
    ];
    let mut args = vec!["--index", "2", "--set", "wind.kind=\"field\""];
    for s in set {
        args.extend(["--set", s]);
    }
    fowt_wind(&args, &bts);
    let mut field = set.to_vec();
    field.push("wind.kind=\"field\"");
    let generated = run(&oc3(&field), 2);
    let file = format!("wind.file=\"{}\"", bts.display());
    let read = run(
        &oc3(&[
            "wind.ti=0.14",
            "simulation.duration=40",
            "wind.kind=\"turbsim\"",
            &file,
        ]),
        2,
    );
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(read.channels, generated.channels);
    for (c, (a, b)) in zip("channels", &read.columns, &generated.columns).enumerate() {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(a), bits(b), "{}: bit-identical", read.channels[c].name);
    }
    // The field is turbulent, so the check compares something that varies.
    let v = &generated.columns[Fixed::Wind1VelY.index()];
    assert!(
        v.iter().any(|&x| x.abs() > 0.1),
        "the field has lateral turbulence"
    );
}

/// Energy of `x` (mean removed, Hann window) in the band `[lo, hi]` Hz, sampled at `dt`.
fn band_energy(x: &[f64], dt: f64, lo: f64, hi: f64) -> f64 {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let w: Vec<f64> = x
        .iter()
        .enumerate()
        .map(|(k, v)| (v - mean) * (1.0 - (2.0 * PI * k as f64 / n as f64).cos()) * 0.5)
        .collect();
    let df = 1.0 / (n as f64 * dt);
    let (k0, k1) = ((lo / df).ceil() as usize, (hi / df).floor() as usize);
    (k0..=k1)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, v) in w.iter().enumerate() {
                let a = 2.0 * PI * (k * j) as f64 / n as f64;
                re += v * a.cos();
                im -= v * a.sin();
            }
            re * re + im * im
        })
        .sum()
}

#[test]
fn the_field_gives_the_blade_root_2p_and_3p_energy_the_hub_series_lacks() {
    // Near rated (11.4 m/s, TI 0.14, where the peer run of issue 14 was made), four
    // realisations of 220 s, the first 20 s of start-up left out: RootMyb1's energy in
    // the bands (n ± ¼) P around the mean rotor speed's harmonics, summed over the seeds.
    // A blade sweeping the field's eddies sees them at 2P and 3P; the hub series applies one
    // speed to the whole disc and leaves there only the rotor's response to the turbulence
    // at those frequencies. The peer (TurbSim fields vs a hub series, two seeds) found 2–6×
    // at 2P. Each band holds ≈ 20 bins per seed (df = 0.005 Hz, P ≈ 0.2 Hz), so each sum has
    // ≈ 100 degrees of freedom after the Hann window (relative std ≈ √(2/100) = 0.14, 0.2 on
    // a ratio): the lower bound 1.5 is 2.5σ above the ratio ≈ 1 that a field sampled at the
    // hub point alone would give (at a measured 2.1), the upper bound 10 far above the
    // peer's 6. Rigid blades: no flap mode (≈ 0.7 Hz in OpenFAST) lifts 3P as the peer's do.
    let kinds = ["\"hub\"", "\"field\""].map(|kind| {
        oc3(&[
            "wind.ti=0.14",
            &format!("wind.kind={kind}"),
            "simulation.duration=220",
        ])
    });
    let runs: Vec<(usize, [f64; 3])> = (0..8)
        .into_par_iter()
        .map(|i| {
            let (k, seed) = (i / 4, i as u64 % 4);
            let r = run(&kinds[k], seed);
            let skip = 200; // 20 s at output_dt 0.1 s
            let flap = &r.columns[Fixed::RootMyb1.index()][skip..];
            let rpm = &r.columns[Fixed::RotSpeed.index()][skip..];
            assert_eq!(flap.len(), 2001, "200 s at 0.1 s, both ends");
            let p = rpm.iter().sum::<f64>() / rpm.len() as f64 / 60.0;
            let band = |n: f64| band_energy(flap, 0.1, (n - 0.25) * p, (n + 0.25) * p);
            (k, [band(1.0), band(2.0), band(3.0)])
        })
        .collect();
    let mut energy = [[0.0; 3]; 2];
    for (k, e) in runs {
        for (sum, e) in energy[k].iter_mut().zip(e) {
            *sum += e;
        }
    }
    for (h, (hub, field)) in energy[0].iter().zip(&energy[1]).enumerate() {
        let ratio = finite("field / hub", h, field / hub);
        println!("RootMyb1 {}P energy: field / hub = {ratio:.2}", h + 1);
        if h > 0 {
            assert!((1.5..10.0).contains(&ratio), "{}P: {ratio}", h + 1);
        }
    }
}

/// The message of a scenario that fails to load, from a file `case.toml` in `dir` with the
/// default scenario's contents and `wind` as its `[wind]` table.
fn load_error(dir: &Path, wind: &str, extra: &str) -> String {
    let text = std::fs::read_to_string(root().join("scenarios/oc3_hywind.toml")).unwrap();
    let data = root().join("scenarios/data");
    let mut out = String::new();
    let mut in_wind = false;
    for line in text.lines() {
        if line.starts_with('[') {
            in_wind = line == "[wind]";
            if in_wind {
                out += &format!("[wind]\n{wind}\n");
            }
        }
        if !in_wind {
            out += &line.replace("file = \"data", &format!("file = \"{}", data.display()));
            out += "\n";
        }
    }
    out = out.replace("duration = 600.0", extra);
    let path = dir.join("case.toml");
    std::fs::write(&path, out).unwrap();
    match scenario::load(&path, &[]) {
        Ok(_) => panic!("{wind}: loads"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_wind_inputs_name_the_file_and_the_field() {
    let dir = scratch("errors");
    let bts = dir.join("short.bts");
    fowt_wind(
        &[
            "--set",
            "wind.ti=0.1",
            "--points",
            "5",
            "--set",
            "simulation.duration=20",
        ],
        &bts,
    );
    let base = "speed = 11.4\nti = 0.1\nspectrum = \"kaimal\"\nshear_exponent = 0.14";
    let case = dir.join("case.toml");
    let name = case.display().to_string();
    for (wind, extra, field, reason) in [
        (
            "kind = \"turbsim\"",
            "duration = 20.0",
            "wind.file",
            "missing",
        ),
        (
            "kind = \"turbsim\"\nfile = \"absent.bts\"",
            "duration = 20.0",
            "wind.file",
            "absent.bts",
        ),
        (
            "kind = \"hub\"\nfile = \"short.bts\"",
            "duration = 20.0",
            "wind.file",
            "turbsim",
        ),
        (
            "kind = \"turbsim\"\nfile = \"short.bts\"",
            "duration = 600.0",
            "wind.file",
            "lasts",
        ),
        (
            "kind = \"turbsim\"\nfile = \"short.bts\"",
            "duration = 20.0",
            "wind.speed",
            "mean speed",
        ),
        (
            "kind = \"field\"\n[wind.grid]\nextent = 100.0",
            "duration = 20.0",
            "wind.grid",
            "cover",
        ),
        (
            "kind = \"field\"\n[wind.grid]\npoints = 1",
            "duration = 20.0",
            "wind.grid.points",
            "2..=",
        ),
        (
            "kind = \"hub\"\n[wind.grid]\npoints = 9",
            "duration = 20.0",
            "wind.grid",
            "field",
        ),
        ("kind = \"gust\"", "duration = 20.0", "wind.kind", "gust"),
    ] {
        let mut table = format!("{base}\n{wind}");
        if field == "wind.speed" {
            table = table.replace("speed = 11.4", "speed = 15.0");
        }
        let message = load_error(&dir, &table, extra);
        println!("{message}");
        assert!(message.contains(&name), "names the file: {message}");
        assert!(
            message.contains(&format!("`{field}`")),
            "names {field}: {message}"
        );
        assert!(message.contains(reason), "says {reason}: {message}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_batch_shares_each_bins_plan_and_gives_each_realisation_its_own_field() {
    // The fatigue scatter study (six seeds per bin): realisations 0, 1 (bin 0) and 6, 7
    // (bin 1) in one batch, which builds one plan per bin, and each alone, which builds its
    // own: the same series bit for bit, whatever the batch.
    let path = root().join("scenarios/fatigue_scatter.toml");
    let set = [
        "wind.kind=\"field\"",
        "simulation.duration=10",
        "simulation.transient=0",
    ]
    .map(String::from);
    let s = scenario::load(&path, &set).expect("the study loads");
    let indices = [0, 1, 6, 7];
    let together = ensemble::run(&CpuRunner, &s, &indices, &indices).expect("batch");
    let bits = |r: &ensemble::Realisation| -> Vec<Vec<u64>> {
        let series = r.series.as_ref().expect("kept series");
        let column = |c: Fixed| {
            series.columns[c.index()]
                .iter()
                .map(|x| x.to_bits())
                .collect()
        };
        vec![
            column(Fixed::RootMyb1),
            column(Fixed::Wind1VelX),
            column(Fixed::Wind1VelZ),
        ]
    };
    for (r, &i) in zip("realisations", &together, &indices) {
        assert_eq!(r.status, Status::Ok, "realisation {i}");
        let alone = ensemble::run(&CpuRunner, &s, &[i], &[i]).expect("alone");
        assert_eq!(bits(r), bits(&alone[0]), "realisation {i}: batch and alone");
    }
    assert_ne!(
        bits(&together[0]),
        bits(&together[1]),
        "seeds of a bin differ"
    );
    let mean = |r: &ensemble::Realisation| r.stats[Fixed::Wind1VelX.index()].mean;
    assert!(
        mean(&together[2]) > mean(&together[0]),
        "bin 1 is windier than bin 0"
    );
}
