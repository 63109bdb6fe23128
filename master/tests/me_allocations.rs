//! Heap allocations per communication step of the paper mission, all Co-Simulation and with
//! the plant as Model Exchange (`cosim::MeSlave`): counted by a global allocator around two
//! flights of different lengths (setup, rows and output cancel in the difference). The loop
//! allocates nothing per step. The ME slave's arithmetic is on a stack vector
//! (`cosim::me::PADDED`), so what is left is what `ode_solvers`' `Dopri5::integrate` allocates
//! per integration and cannot be told not to: its 7 stage vectors' `Vec` and the two `Vec`s of
//! its output list; an integration restarts every sample (the inputs jump), so 3 per step.
//! (On `DVector` it was 56 per step.) The numbers are printed (`--nocapture`) and bounded
//! here, so that a change of them is seen.

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

use master::{Options, Scenario};

struct Counting;

static ALLOCS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Allocations of one flight of `file` cut to `duration` s, rows every 1 s.
fn allocations(file: &str, duration: f64) -> u64 {
    let mut sc = Scenario::from_path(root().join("scenarios").join(file)).expect("scenario");
    sc.duration = duration;
    sc.output_interval = Some(1.0);
    let opts = Options {
        fmus: vec![
            ("plant".into(), root().join("dist/QuadrotorPlant.fmu")),
            (
                "controller".into(),
                root().join("dist/QuadrotorController.fmu"),
            ),
        ],
        presets_dir: root().join("fmu-controller/presets"),
        ..Options::default()
    };
    let before = ALLOCS.load(Ordering::Relaxed);
    let run = master::run(&sc, &opts).expect("flight");
    let n = ALLOCS.load(Ordering::Relaxed) - before;
    assert!(run.ok(), "{:?}", run.failure);
    n
}

#[test]
fn allocations_per_step() {
    let per_step = |file: &str| {
        let (short, long) = (allocations(file, 2.0), allocations(file, 4.0));
        long.saturating_sub(short) as f64 / 2000.0
    };
    let cs = per_step("paper_mission.json");
    let me = per_step("paper_mission_me.json");
    println!("allocations per 1 ms step: all CS {cs:.2}, plant as ME {me:.2}");
    assert!(cs < 0.05, "the loop allocates per step: {cs}");
    // ode_solvers 0.6.2's Dopri5::integrate, one integration per sample
    assert!(me <= 3.0, "{me}");
}
