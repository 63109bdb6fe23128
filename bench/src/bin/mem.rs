//! Memory per instance: 1000 instances of each FMU through `fmi2Instantiate` (C entry
//! points, in process), set up and initialized for the paper mission, then stepped once.
//! Reports the heap bytes live per instance (a counting global allocator: live and peak
//! bytes of the whole process) and the resident-set growth per instance (/proc/self/statm),
//! plus `size_of` of the model structs, the value-store length, and the time to instantiate,
//! initialize and step one instance.
//!
//! `mem [N]` (default 1000). One JSON object per FMU.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use bench::abi::Fmu;
use bench::{ports, PLANT_MISSION};
use fmi_cs::Model;
use fmu_controller::Controller;
use fmu_plant::Plant;

struct Counting;
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
static COUNT: AtomicUsize = AtomicUsize::new(0);

fn grow(n: usize) {
    let now = LIVE.fetch_add(n, Relaxed) + n;
    PEAK.fetch_max(now, Relaxed);
    COUNT.fetch_add(1, Relaxed);
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        grow(l.size());
        unsafe { System.alloc(l) }
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        grow(l.size());
        unsafe { System.alloc_zeroed(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size(), Relaxed);
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        if n >= l.size() {
            grow(n - l.size());
        } else {
            LIVE.fetch_sub(l.size() - n, Relaxed);
            COUNT.fetch_add(1, Relaxed);
        }
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn rss_bytes() -> usize {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap();
    let pages: usize = s.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

fn measure<M: Model>(name: &str, n: usize, make: impl Fn() -> Fmu<M>) {
    // warm up anything lazily allocated once per process (GUID, tables)
    drop(make());
    let (live0, rss0) = (LIVE.load(Relaxed), rss_bytes());
    PEAK.store(live0, Relaxed);
    let c0 = COUNT.load(Relaxed);
    let t0 = std::time::Instant::now();
    let v: Vec<Fmu<M>> = (0..n).map(|_| make()).collect();
    let us = t0.elapsed().as_secs_f64() * 1e6 / n as f64;
    let (live1, rss1, peak) = (LIVE.load(Relaxed), rss_bytes(), PEAK.load(Relaxed));
    let allocs = COUNT.load(Relaxed) - c0;
    let vec_bytes = n * std::mem::size_of::<Fmu<M>>();
    println!(
        "{{\"fmu\": \"{name}\", \"instances\": {n}, \"heap_live_bytes_per_instance\": {}, \
         \"heap_peak_bytes_per_instance\": {}, \"allocations_per_instance\": {}, \
         \"rss_delta_bytes_per_instance\": {}, \"size_of_model\": {}, \"variables\": {}, \
         \"us_per_instantiate_init_step\": {:.1}}}",
        (live1 - live0 - vec_bytes) / n,
        (peak - live0 - vec_bytes) / n,
        allocs / n,
        rss1.saturating_sub(rss0) / n,
        std::mem::size_of::<M>(),
        M::VARIABLES.len(),
        us
    );
    drop(v);
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map_or(1000, |s| s.parse().expect("N"));
    measure::<Plant>("QuadrotorPlant", n, || {
        let mut p = Fmu::<Plant>::initialized("plant", 120.0, &PLANT_MISSION);
        assert_eq!(p.do_step(0.0, 1e-3), bench::abi::OK);
        p
    });
    let meas0 = {
        let mut p = Fmu::<Plant>::initialized("plant", 120.0, &PLANT_MISSION);
        let mut m = [0.0; 12];
        p.get_real(&ports().plant_out, &mut m);
        m
    };
    measure::<Controller>("QuadrotorController", n, || {
        let mut c = Fmu::<Controller>::instantiate("controller");
        c.setup(0.0, Some(120.0));
        c.enter_init();
        c.set_real(&ports().controller_in, &meas0);
        c.exit_init();
        assert_eq!(c.do_step(0.0, 1e-3), bench::abi::OK);
        c
    });
}
