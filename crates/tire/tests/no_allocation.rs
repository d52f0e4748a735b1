//! Evaluating a tire allocates nothing: a counting global allocator sees no allocation while
//! every shipped model is evaluated over a grid of operating points, in both slip modes, and
//! the slip kinematics and transient-slip update run.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use yawlab_tire::slip::{steady_slip, WheelVelocity};
use yawlab_tire::transient::TransientSlip;
use yawlab_tire::{SlipMode, Tire, TireInput, TireModel};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Set on the thread under test only: the test harness's other threads (its main
    /// thread waits and reports) may allocate at any time.
    static COUNTING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn evaluation_does_not_allocate() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tir");
    let tires: Vec<Tire> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "tir"))
        .map(|p| Tire::from_file(p).unwrap())
        .collect();
    assert_eq!(tires.len(), 11);
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    let mut sum = 0.0;
    for tire in &tires {
        let fz0 = tire.nominal_load_n();
        let lengths = tire.relaxation_lengths(fz0);
        let mut state = TransientSlip::default();
        for i in 0..200 {
            let s = i as f64 / 199.0;
            let v = WheelVelocity {
                vx_mps: 30.0 * s - 2.0,
                vy_mps: 1.0 - 2.0 * s,
                omega_radps: 100.0 * s,
            };
            let re = tire.effective_rolling_radius_m(fz0, v.omega_radps);
            let slip = steady_slip(&v, re, tire.low_speed_threshold_mps());
            state.advance(&slip, v.vx_mps, &lengths, 1e-3);
            let (kappa, alpha_rad) = state.slip();
            let input = TireInput {
                fz_n: fz0 * 2.0 * s,
                kappa,
                alpha_rad,
                gamma_rad: 0.02,
                vx_mps: v.vx_mps,
                mu: 0.2 + s,
            };
            for mode in [SlipMode::Pure, SlipMode::Combined] {
                let f = tire.evaluate(&input, mode);
                sum += f.fx_n + f.fy_n + f.mz_nm + f.mx_nm + f.my_nm;
            }
            sum += tire.slip_stiffness(input.fz_n).cornering_n_per_rad;
        }
    }
    COUNTING.with(|c| c.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(sum.is_finite());
    assert_eq!(after - before, 0, "allocations during evaluation");
}
