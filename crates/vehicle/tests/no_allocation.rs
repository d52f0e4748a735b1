//! The plant step allocates nothing: a counting global allocator sees no allocation while
//! the presets are stepped through steering, driving, braking to a stop (brake lock and
//! the low-speed slip limits), on a split-mu road with patches, in a batch, and with
//! `step_with_outputs`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use yawlab_vehicle::{load_vehicle, Friction, FrictionPatch, Road, VehicleInput};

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
fn stepping_does_not_allocate() {
    let road = Road {
        friction: Friction::Patches {
            base_mu: 1.0,
            patches: vec![FrictionPatch {
                x_min_m: 5.0,
                x_max_m: 15.0,
                y_min_m: 0.0,
                y_max_m: 10.0,
                mu: 0.3,
            }],
        },
        grade_rad: 0.02,
    };
    for name in ["seed_car", "sedan", "ev_awd"] {
        let vehicle = load_vehicle(name).unwrap();
        let mut states = vec![vehicle.initial_state(15.0, 0.0, 0.0, 0.0); 3];
        let mut inputs = vec![VehicleInput::default(); 3];
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        COUNTING.with(|c| c.set(true));
        let mut sum = 0.0;
        for k in 0..3500 {
            let t = k as f64 * 1e-3;
            let braking = t > 0.5;
            for (j, u) in inputs.iter_mut().enumerate() {
                u.steering_wheel_angle_rad = 0.6 * (3.0 * t + j as f64).sin();
                u.drive_torque_nm = if braking { [0.0; 4] } else { [200.0; 4] };
                u.brake_torque_nm = if braking { [3000.0; 4] } else { [0.0; 4] };
            }
            vehicle.step_batch(&mut states, &inputs, &road, 1e-3);
            let o = vehicle.outputs(&states[0], &inputs[0], &road);
            sum += o.ay_mps2 + o.wheels.fz_n[0];
            let o = vehicle.step_with_outputs(&mut states[1], &inputs[1], &road, 1e-3);
            sum += o.ax_mps2;
        }
        COUNTING.with(|c| c.set(false));
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert!(sum.is_finite());
        assert!(
            states[0].vx_mps.abs() < 0.5,
            "{name}: stopped by the brakes"
        );
        assert_eq!(after - before, 0, "{name}: allocations while stepping");
    }
}
