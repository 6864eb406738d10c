//! The soak at a reduced length (the `soak` example runs it for an hour): random controls on
//! rough ground for creatures of every kind, through the plugin.

#[path = "../examples/soak/run.rs"]
mod run;

#[test]
fn two_simulated_minutes_of_random_controls_on_rough_ground() {
    let cfg = run::Soak { minutes: 2.0, count: 100, seed: 7 };
    let report = run::soak(cfg).unwrap_or_else(|failure| panic!("soak failed: {failure}"));
    eprintln!("soak: {report}");
    assert_eq!(report.creatures, 300);
    // Two minutes of 60 Hz ticks, up to a tick of rounding.
    assert!(report.ticks.abs_diff(7200) <= 1, "{} ticks", report.ticks);
    assert_eq!(report.checks, 1200);
    // Walkers' feet were checked at all.
    assert!(report.worst_reach > 0.1 && report.body.0 <= report.body.1);
}
