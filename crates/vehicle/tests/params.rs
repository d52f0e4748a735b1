//! Vehicle parameter files: the presets load, bad files are refused with errors naming the
//! key (and the allowed range, or the paths tried), and user files find tires next to them.
// VehicleError is large by design (file, key, value, rule); the helpers pass it on.
#![allow(clippy::result_large_err)]

use std::path::{Path, PathBuf};

use yawlab_tire::tir::TirFile;
use yawlab_tire::{Tire, TireModel};
use yawlab_vehicle::{
    load_vehicle, load_vehicle_parts, preset_names, preset_toml, shipped_tire_names,
    shipped_tire_text, vehicle_params_from_toml, DrivenAxles, PowertrainKind, Road, VehicleError,
    VehicleInput, GRAVITY_MPS2,
};

/// A fresh, empty folder under the system temp folder, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "yawlab-vehicle-params-{}-{tag}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.0.join(name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).unwrap();
        }
        std::fs::write(&path, text).unwrap();
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn seed_text() -> &'static str {
    preset_toml("seed_car").expect("the seed_car preset exists")
}

/// Index of the line that sets `key` in `[section]`.
fn key_line(text: &str, section: &str, key: &str) -> usize {
    let lines: Vec<&str> = text.lines().collect();
    let header = format!("[{section}]");
    let start = lines
        .iter()
        .position(|l| l.trim() == header)
        .unwrap_or_else(|| panic!("no section {header}"));
    let found = lines[start + 1..]
        .iter()
        .take_while(|l| !l.trim_start().starts_with('['))
        .position(|l| {
            l.split('=')
                .next()
                .is_some_and(|k| l.contains('=') && k.trim() == key)
        })
        .unwrap_or_else(|| panic!("no key {key} in {header}"));
    start + 1 + found
}

/// `text` with `key` of `[section]` set to `value` (a TOML value as written).
fn with_value(text: &str, section: &str, key: &str, value: &str) -> String {
    let i = key_line(text, section, key);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    lines[i] = format!("{key} = {value}");
    lines.join("\n")
}

/// `text` without the line of `key` in `[section]`.
fn without_key(text: &str, section: &str, key: &str) -> String {
    let i = key_line(text, section, key);
    let mut lines: Vec<&str> = text.lines().collect();
    lines.remove(i);
    lines.join("\n")
}

/// Load `text` written to a file in a temp folder.
fn load_text(tag: &str, text: &str) -> Result<yawlab_vehicle::Vehicle, VehicleError> {
    let dir = TempDir::new(tag);
    let path = dir.write("car.toml", text);
    load_vehicle(path.to_str().unwrap())
}

/// The key, value and rule of an `Invalid` error (panics on any other outcome).
fn invalid(result: Result<yawlab_vehicle::Vehicle, VehicleError>) -> (String, String, String) {
    match result {
        Err(VehicleError::Invalid {
            key,
            value,
            allowed,
            ..
        }) => (key, value, allowed),
        Err(e) => panic!("expected VehicleError::Invalid, got {e}"),
        Ok(_) => panic!("expected VehicleError::Invalid, the vehicle was built"),
    }
}

#[test]
fn preset_names_and_texts() {
    assert_eq!(preset_names(), &["seed_car", "sedan", "ev_awd", "bmw_320i"]);
    for name in preset_names() {
        assert!(preset_toml(name).is_some(), "{name}");
    }
    assert!(preset_toml("no_such_car").is_none());
}

#[test]
fn presets_parse_validate_and_build() {
    for name in preset_names() {
        let params = vehicle_params_from_toml(preset_toml(name).unwrap(), name)
            .unwrap_or_else(|e| panic!("{e}"));
        let (loaded, front, rear) = load_vehicle_parts(name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(params, loaded);
        let vehicle = load_vehicle(name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(vehicle.params(), &params);
        assert_eq!(
            vehicle.tire(0).nominal_load_n(),
            front.nominal_load_n(),
            "{name}"
        );
        assert_eq!(
            vehicle.tire(3).unloaded_radius_m(),
            rear.unloaded_radius_m(),
            "{name}"
        );
    }
}

#[test]
fn seed_car_matches_the_seed_paper() {
    let (p, front, rear) = load_vehicle_parts("seed_car").unwrap();
    assert_eq!(p.mass.mass_kg, 980.0);
    assert_eq!(p.geometry.wheelbase_m, 2.443);
    assert_eq!(p.geometry.cg_height_m, 0.53);
    assert_eq!(p.geometry.cg_to_rear_axle_m, 1.460);
    assert_eq!(p.tires.front, "seed_car_pac89.tir");
    assert_eq!(p.tires.rear, "seed_car_pac89.tir");
    assert_eq!(p.powertrain.kind, PowertrainKind::IndependentMotors);
    assert_eq!(p.powertrain.driven, DrivenAxles::Rear);
    for tire in [&front, &rear] {
        assert!((tire.unloaded_radius_m() - 0.3406).abs() < 1e-12);
        assert_eq!(tire.describe().model, "PAC89");
    }
}

#[test]
fn sedan_is_a_front_drive_pac2002_car() {
    let (p, front, _) = load_vehicle_parts("sedan").unwrap();
    assert!((1500.0..=1600.0).contains(&p.mass.mass_kg));
    assert!((2.7..=2.8).contains(&p.geometry.wheelbase_m));
    assert_eq!(p.tires.front, "Sedan_Pac02Tire.tir");
    assert_eq!(p.powertrain.kind, PowertrainKind::OpenDifferential);
    assert_eq!(p.powertrain.driven, DrivenAxles::Front);
    assert_eq!(front.describe().model, "PAC2002");
}

#[test]
fn ev_awd_is_the_sedan_on_four_independent_motors() {
    let (p, front, rear) = load_vehicle_parts("ev_awd").unwrap();
    let (sedan, _, _) = load_vehicle_parts("sedan").unwrap();
    // The sedan's body, suspension geometry, tires and steering.
    let g = &p.geometry;
    assert_eq!(g.wheelbase_m, sedan.geometry.wheelbase_m);
    assert_eq!(g.track_front_m, sedan.geometry.track_front_m);
    assert_eq!(g.track_rear_m, sedan.geometry.track_rear_m);
    assert_eq!(g.body_width_m, sedan.geometry.body_width_m);
    assert_eq!(g.body_length_m, sedan.geometry.body_length_m);
    assert_eq!(p.tires, sedan.tires);
    assert_eq!(p.steering, sedan.steering);
    assert_eq!(p.aero.drag_area_m2, sedan.aero.drag_area_m2);
    let s = &p.suspension;
    assert_eq!(
        s.roll_stiffness_front_share,
        sedan.suspension.roll_stiffness_front_share
    );
    assert_eq!(
        s.roll_centre_height_front_m,
        sedan.suspension.roll_centre_height_front_m
    );
    assert_eq!(
        s.roll_centre_height_rear_m,
        sedan.suspension.roll_centre_height_rear_m
    );
    assert_eq!(front.describe().model, "PAC2002");
    assert_eq!(rear.describe().model, "PAC2002");
    // The battery: a mid-size EV's mass, a lower CG, less front-heavy than the
    // front-drive sedan (61 %) but not 50/50: 50-56 % front, as AWD EVs on converted
    // front-engine platforms.
    assert!((1800.0..=2000.0).contains(&p.mass.mass_kg));
    assert!(g.cg_height_m < sedan.geometry.cg_height_m);
    let front_share = g.cg_to_rear_axle_m / g.wheelbase_m;
    assert!((0.50..=0.56).contains(&front_share), "{front_share}");
    // One motor per wheel, faster than the hydraulic brakes.
    assert_eq!(p.powertrain.kind, PowertrainKind::IndependentMotors);
    assert_eq!(p.powertrain.driven, DrivenAxles::All);
    assert!((500.0..=1500.0).contains(&p.powertrain.max_wheel_torque_nm));
    assert!((0.010..=0.020).contains(&p.powertrain.time_constant_s));
    assert!(p.powertrain.time_constant_s < p.brakes.time_constant_s);
}

#[test]
fn ev_awd_drives_each_wheel_on_its_own_up_to_the_motor_limit() {
    let vehicle = load_vehicle("ev_awd").unwrap();
    let t_max = vehicle.params().powertrain.max_wheel_torque_nm;
    let tau = vehicle.params().powertrain.time_constant_s;
    let road = Road::uniform(1.0);
    // Each wheel alone: only that motor builds torque. 0.2 s is 13 time constants: within
    // exp(-13.3) = 1.6e-6 of the command.
    for i in 0..4 {
        let mut input = VehicleInput::default();
        input.drive_torque_nm[i] = 300.0;
        let mut s = vehicle.initial_state(10.0, 0.0, 0.0, 0.0);
        for _ in 0..200 {
            vehicle.step(&mut s, &input, &road, 1e-3);
        }
        for j in 0..4 {
            let expected = if j == i { 300.0 } else { 0.0 };
            assert!(
                (s.drive_torque_nm[j] - expected).abs() <= 1e-5 * 300.0,
                "command on wheel {i}: wheel {j} has {} N*m",
                s.drive_torque_nm[j]
            );
        }
    }
    // Four different commands, beyond the limit both ways (drive and regeneration): each
    // wheel its own, clamped to +-max_wheel_torque_nm; one time constant in, 63 % of it.
    let commands = [2.0 * t_max, -2.0 * t_max, 0.5 * t_max, -0.25 * t_max];
    let input = VehicleInput {
        drive_torque_nm: commands,
        ..VehicleInput::default()
    };
    let mut s = vehicle.initial_state(10.0, 0.0, 0.0, 0.0);
    let steps = (tau / 1e-3).round() as usize;
    for _ in 0..steps {
        vehicle.step(&mut s, &input, &road, 1e-3);
    }
    let clamped = commands.map(|c: f64| c.clamp(-t_max, t_max));
    for (j, (torque, want)) in s.drive_torque_nm.iter().zip(clamped).enumerate() {
        let share = torque / want;
        assert!(
            (share - (1.0 - (-1.0f64).exp())).abs() < 0.01,
            "wheel {j}: {share} of its command after one time constant"
        );
    }
    for _ in steps..200 {
        vehicle.step(&mut s, &input, &road, 1e-3);
    }
    for (j, (torque, want)) in s.drive_torque_nm.iter().zip(clamped).enumerate() {
        assert!(
            (torque - want).abs() <= 1e-5 * want.abs(),
            "wheel {j}: {torque} N*m for {want} N*m"
        );
    }
}

#[test]
fn preset_static_loads_are_near_the_tire_nominal_load() {
    for name in preset_names() {
        let (p, front, rear) = load_vehicle_parts(name).unwrap();
        let l = p.geometry.wheelbase_m;
        let lr = p.geometry.cg_to_rear_axle_m;
        let w = p.mass.mass_kg * GRAVITY_MPS2;
        let front_load = w * lr / l / 2.0;
        let rear_load = w * (l - lr) / l / 2.0;
        for (load, tire) in [(front_load, &front), (rear_load, &rear)] {
            let ratio = load / tire.nominal_load_n();
            assert!(
                (0.4..=1.5).contains(&ratio),
                "{name}: static load {load} N is {ratio} times the nominal load"
            );
        }
        // The plant computes the same static loads.
        let vehicle = load_vehicle(name).unwrap();
        let loads = vehicle.static_loads_n();
        for (i, expected) in [front_load, front_load, rear_load, rear_load]
            .into_iter()
            .enumerate()
        {
            assert!((loads[i] - expected).abs() <= 1e-9 * expected, "{name} {i}");
        }
    }
}

#[test]
fn negative_mass_is_refused_naming_the_key_and_range() {
    let text = with_value(seed_text(), "mass", "mass_kg", "-3");
    let result = load_text("negative-mass", &text);
    let message = result.as_ref().err().map(ToString::to_string).unwrap();
    assert!(message.contains("mass.mass_kg = -3"), "{message}");
    assert!(message.contains("car.toml"), "{message}");
    let (key, value, allowed) = invalid(result);
    assert_eq!(key, "mass.mass_kg");
    assert_eq!(value, "-3");
    assert_eq!(allowed, "must be > 0 kg");
}

#[test]
fn cg_outside_the_wheelbase_is_refused() {
    for value in ["-0.2", "0.0", "2.443", "3.0"] {
        let text = with_value(seed_text(), "geometry", "cg_to_rear_axle_m", value);
        let (key, _, allowed) = invalid(load_text("cg", &text));
        assert_eq!(key, "geometry.cg_to_rear_axle_m", "{value}");
        assert_eq!(
            allowed,
            "the CG must lie between the axles: 0 < cg_to_rear_axle_m < \
             geometry.wheelbase_m = 2.443",
            "{value}"
        );
    }
}

#[test]
fn out_of_range_values_are_refused_naming_the_key() {
    // (section, key, value, expected key, a piece of the rule)
    let cases = [
        ("mass", "mass_kg", "nan", "mass.mass_kg", "finite"),
        (
            "mass",
            "yaw_inertia_kgm2",
            "inf",
            "mass.yaw_inertia_kgm2",
            "finite",
        ),
        (
            "mass",
            "roll_inertia_kgm2",
            "0.0",
            "mass.roll_inertia_kgm2",
            "> 0",
        ),
        (
            "geometry",
            "track_rear_m",
            "-1.0",
            "geometry.track_rear_m",
            "> 0",
        ),
        (
            "geometry",
            "body_width_m",
            "1.2",
            "geometry.body_width_m",
            "wider track",
        ),
        (
            "geometry",
            "body_length_m",
            "2.0",
            "geometry.body_length_m",
            "wheelbase",
        ),
        (
            "suspension",
            "roll_stiffness_front_share",
            "1.1",
            "suspension.roll_stiffness_front_share",
            "[0, 1]",
        ),
        (
            "suspension",
            "roll_damping_nms_per_rad",
            "-1.0",
            "suspension.roll_damping_nms_per_rad",
            ">= 0",
        ),
        (
            "suspension",
            "roll_centre_height_front_m",
            "0.6",
            "suspension.roll_centre_height_front_m",
            "below the CG",
        ),
        (
            "suspension",
            "roll_centre_height_rear_m",
            "-0.6",
            "suspension.roll_centre_height_rear_m",
            "-0.5",
        ),
        (
            "suspension",
            "pitch_centre_height_m",
            "0.6",
            "suspension.pitch_centre_height_m",
            "cg_height_m = 0.53",
        ),
        (
            "wheels",
            "unsprung_mass_kg",
            "245.0",
            "wheels.unsprung_mass_kg",
            "4 * value < mass.mass_kg = 980 kg",
        ),
        (
            "wheels",
            "static_camber_rear_rad",
            "0.25",
            "wheels.static_camber_rear_rad",
            "rad",
        ),
        (
            "tires",
            "rolling_resistance_fallback",
            "0.2",
            "tires.rolling_resistance_fallback",
            "[0, 0.1]",
        ),
        (
            "tires",
            "front",
            "\"  \"",
            "tires.front",
            "tire property file",
        ),
        ("steering", "ratio", "0.0", "steering.ratio", "> 0"),
        (
            "steering",
            "ackermann",
            "-0.1",
            "steering.ackermann",
            "[0, 1]",
        ),
        (
            "steering",
            "max_road_wheel_angle_rad",
            "1.3",
            "steering.max_road_wheel_angle_rad",
            "(0, 1.2)",
        ),
        (
            "powertrain",
            "max_wheel_torque_nm",
            "-800.0",
            "powertrain.max_wheel_torque_nm",
            "> 0 N*m",
        ),
        (
            "powertrain",
            "time_constant_s",
            "-0.01",
            "powertrain.time_constant_s",
            ">= 0 s",
        ),
        (
            "brakes",
            "max_torque_rear_nm",
            "0.0",
            "brakes.max_torque_rear_nm",
            "> 0 N*m",
        ),
        ("aero", "drag_area_m2", "-0.1", "aero.drag_area_m2", ">= 0"),
        (
            "aero",
            "downforce_front_share",
            "2.0",
            "aero.downforce_front_share",
            "[0, 1]",
        ),
        (
            "aero",
            "air_density_kg_per_m3",
            "0.0",
            "aero.air_density_kg_per_m3",
            "drag_area_m2",
        ),
    ];
    for (section, k, value, expected_key, rule) in cases {
        let text = with_value(seed_text(), section, k, value);
        let (key, _, allowed) = invalid(load_text("range", &text));
        assert_eq!(key, expected_key, "{section}.{k} = {value}");
        assert!(allowed.contains(rule), "{section}.{k} = {value}: {allowed}");
    }
}

#[test]
fn edge_values_that_are_allowed() {
    let mut text = seed_text().to_string();
    for (section, key, value) in [
        ("powertrain", "time_constant_s", "0.0"),
        ("brakes", "time_constant_s", "0.0"),
        ("suspension", "roll_damping_nms_per_rad", "0.0"),
        ("suspension", "roll_stiffness_front_share", "1.0"),
        ("suspension", "roll_centre_height_rear_m", "-0.5"),
        ("suspension", "pitch_centre_height_m", "0.53"),
        ("steering", "ackermann", "0.0"),
        ("aero", "drag_area_m2", "0.0"),
        // No drag and no downforce: the density is not used.
        ("aero", "air_density_kg_per_m3", "0.0"),
    ] {
        text = with_value(&text, section, key, value);
    }
    load_text("edges", &text).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn unknown_key_is_refused_naming_it() {
    let text = seed_text().replace("[mass]\n", "[mass]\nmass_in_pounds = 2160.0\n");
    let message = match load_text("unknown-key", &text) {
        Err(VehicleError::Toml { message, .. }) => message,
        other => panic!("expected VehicleError::Toml, got {:?}", other.err()),
    };
    assert!(message.contains("mass_in_pounds"), "{message}");
    assert!(message.contains("line"), "{message}");

    let err = vehicle_params_from_toml(&text, "mine.toml").unwrap_err();
    let shown = err.to_string();
    assert!(shown.starts_with("mine.toml: "), "{shown}");
    assert!(shown.contains("mass_in_pounds"), "{shown}");
}

#[test]
fn missing_key_is_refused_naming_it() {
    let text = without_key(seed_text(), "mass", "yaw_inertia_kgm2");
    match vehicle_params_from_toml(&text, "mine.toml") {
        Err(VehicleError::Toml { file, message }) => {
            assert_eq!(file, "mine.toml");
            assert!(message.contains("yaw_inertia_kgm2"), "{message}");
        }
        other => panic!("expected VehicleError::Toml, got {other:?}"),
    }
    // A defaulted key may be left out.
    let text = without_key(seed_text(), "suspension", "pitch_centre_height_m");
    let p = vehicle_params_from_toml(&text, "mine.toml").unwrap();
    assert_eq!(p.suspension.pitch_centre_height_m, 0.0);
}

#[test]
fn missing_tire_file_is_refused_listing_the_tried_paths() {
    let dir = TempDir::new("missing-tire");
    let text = with_value(seed_text(), "tires", "rear", "\"no_such_tire.tir\"");
    let path = dir.write("car.toml", &text);
    let err = load_vehicle(path.to_str().unwrap()).err().unwrap();
    let message = err.to_string();
    match err {
        VehicleError::TireNotFound {
            key, value, tried, ..
        } => {
            assert_eq!(key, "tires.rear");
            assert_eq!(value, "no_such_tire.tir");
            let next_to_toml = dir.0.join("no_such_tire.tir");
            assert!(
                tried.contains(&next_to_toml.display().to_string()),
                "{tried}"
            );
            assert!(tried.contains("shipped"), "{tried}");
            assert!(tried.contains("seed_car_pac89.tir"), "{tried}");
        }
        other => panic!("expected VehicleError::TireNotFound, got {other}"),
    }
    assert!(message.contains("tires.rear"), "{message}");
}

#[test]
fn broken_tire_file_is_refused() {
    let dir = TempDir::new("broken-tire");
    let broken = shipped_tire_text("seed_car_pac89.tir")
        .unwrap()
        .replace("a3                       = 3036.0", "a3 = 'x'");
    dir.write("broken.tir", &broken);
    let text = with_value(seed_text(), "tires", "front", "\"broken.tir\"");
    let path = dir.write("car.toml", &text);
    match load_vehicle(path.to_str().unwrap()) {
        Err(e @ VehicleError::Tire { .. }) => {
            let message = e.to_string();
            assert!(message.contains("tires.front"), "{message}");
            assert!(message.contains("broken.tir"), "{message}");
            assert!(message.contains("A3"), "{message}");
        }
        other => panic!("expected VehicleError::Tire, got {:?}", other.err()),
    }
}

#[test]
fn user_file_finds_a_tire_next_to_it() {
    let dir = TempDir::new("user-file");
    let tire_text = shipped_tire_text("seed_car_pac89.tir").unwrap().replace(
        "UNLOADED_RADIUS          = 0.3406",
        "UNLOADED_RADIUS = 0.3333",
    );
    dir.write("my_tire.tir", &tire_text);
    dir.write("tires/rear_tire.tir", &tire_text);
    let text = with_value(seed_text(), "tires", "front", "\"my_tire.tir\"");
    let text = with_value(&text, "tires", "rear", "\"tires/rear_tire.tir\"");
    let path = dir.write("my_car.toml", &text);
    let vehicle = load_vehicle(path.to_str().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    for i in 0..4 {
        assert!((vehicle.tire(i).unloaded_radius_m() - 0.3333).abs() < 1e-12);
    }
    // A shipped name still resolves from a user file in a folder without tires.
    let text = with_value(seed_text(), "tires", "front", "\"Sedan_Pac02Tire.tir\"");
    let path = dir.write("other/car.toml", &text);
    let (_, front, rear) = load_vehicle_parts(path.to_str().unwrap()).unwrap();
    assert_eq!(front.describe().model, "PAC2002");
    assert_eq!(rear.describe().model, "PAC89");
}

#[test]
fn every_shipped_tire_file_resolves() {
    let names: Vec<&str> = shipped_tire_names().collect();
    assert_eq!(names.len(), 11);
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/tir");
    for name in names {
        let text = shipped_tire_text(name).unwrap();
        assert_eq!(
            text,
            std::fs::read_to_string(data.join(name)).unwrap(),
            "{name}"
        );
        Tire::from_tir(&TirFile::parse(text, name).unwrap()).unwrap_or_else(|e| panic!("{e}"));
        let toml = with_value(seed_text(), "tires", "front", &format!("\"{name}\""));
        let dir = TempDir::new("shipped");
        let path = dir.write("car.toml", &toml);
        load_vehicle_parts(path.to_str().unwrap()).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    // Every shipped file of data/tir is embedded.
    let on_disk = std::fs::read_dir(&data)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "tir"))
        .count();
    assert_eq!(on_disk, 11);
}

#[test]
fn unknown_preset_and_missing_file() {
    match load_vehicle("no_such_car") {
        Err(VehicleError::UnknownPreset { name, known }) => {
            assert_eq!(name, "no_such_car");
            assert_eq!(known, "seed_car, sedan, ev_awd, bmw_320i");
        }
        other => panic!(
            "expected VehicleError::UnknownPreset, got {:?}",
            other.err()
        ),
    }
    let dir = TempDir::new("missing-file");
    let missing = dir.0.join("absent.toml");
    match load_vehicle(missing.to_str().unwrap()) {
        Err(VehicleError::Io { file, .. }) => assert_eq!(file, missing),
        other => panic!("expected VehicleError::Io, got {:?}", other.err()),
    }
}
