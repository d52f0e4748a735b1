//! Writing an FMU of the plant or of a stability controller: the model description, the
//! binary, and the vehicle in `resources/` (its parameters as TOML and its tire property
//! files, so the FMU stands alone; a controller FMU's controller is built for that vehicle).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use zip::write::SimpleFileOptions;

use crate::description::{model_description, DescriptionInfo, FmiVersion, MODEL_IDENTIFIER};
use crate::instance::{Config, ControllerConfig, CONFIG_FILE};

/// What to export.
#[derive(Clone, Debug)]
pub struct ExportOptions {
    /// The vehicle: a preset name or a vehicle TOML file (as `maneuver --vehicle` takes it).
    pub vehicle: String,
    /// FMI 2.0 or 3.0.
    pub version: FmiVersion,
    /// The FMU binary (this crate's cdylib, `libyawlab_fmu.so`).
    pub library: PathBuf,
    /// Stop time of the description's default experiment, s.
    pub stop_time_s: f64,
    /// A controller FMU of this registry controller (`none`, `pid`, `lqr`) instead of the
    /// plant, with its parameters (a `--controller-config` table).
    pub controller: Option<(String, toml::Table)>,
}

/// What an export wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Exported {
    /// The GUID / instantiation token.
    pub token: String,
    /// The vehicle's name.
    pub vehicle_name: String,
    /// The files in the archive.
    pub files: Vec<String>,
}

/// This crate's cdylib beside the running `fmu` command or in its `deps/` folder (where
/// cargo builds it), `None` when it is in neither.
pub fn library_beside_executable() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    let name = format!("lib{MODEL_IDENTIFIER}.so");
    let dir = exe.parent()?;
    // `cargo build` puts the library beside the command; `cargo run --bin fmu`
    // and `cargo test` leave it in `deps/`.
    [dir.join(&name), dir.join("deps").join(&name)]
        .into_iter()
        .find(|p| p.is_file())
}

/// Write the FMU to `out`.
pub fn export(options: &ExportOptions, out: &Path) -> anyhow::Result<Exported> {
    if !(options.stop_time_s.is_finite() && options.stop_time_s > 0.0) {
        bail!("the stop time {} s is not > 0", options.stop_time_s);
    }
    let files = yawlab_vehicle::load_vehicle_files(&options.vehicle)
        .with_context(|| format!("the vehicle '{}'", options.vehicle))?;
    let library = std::fs::read(&options.library).with_context(|| {
        format!(
            "the FMU binary {} (build it with `cargo build --release -p yawlab-fmu`)",
            options.library.display()
        )
    })?;
    let mut params = files.params.clone();
    let base = |name: &str| {
        Path::new(name)
            .file_name()
            .map_or_else(|| name.to_string(), |n| n.to_string_lossy().into_owned())
    };
    let front_name = base(&params.tires.front);
    let mut tires = vec![(front_name.clone(), files.front_tire.clone())];
    let rear_name = if files.rear_tire == files.front_tire {
        front_name.clone()
    } else {
        let mut name = base(&params.tires.rear);
        if name == front_name {
            name = format!("rear_{name}");
        }
        tires.push((name.clone(), files.rear_tire.clone()));
        name
    };
    params.tires.front = front_name;
    params.tires.rear = rear_name;
    let vehicle_toml = format!(
        "# The vehicle of this FMU, written by yawlab-fmu {} from '{}'.\n{}",
        env!("CARGO_PKG_VERSION"),
        options.vehicle,
        toml::to_string(&params).context("writing the vehicle's parameters")?
    );
    let mut hash = Fnv128::default();
    hash.feed(vehicle_toml.as_bytes());
    for (name, bytes) in &tires {
        hash.feed(name.as_bytes());
        hash.feed(bytes);
    }
    hash.feed(format!("{:?}", options.version).as_bytes());
    let controller = match &options.controller {
        None => None,
        Some((name, parameters)) => {
            let vehicle = yawlab_vehicle::load_vehicle(&options.vehicle)
                .with_context(|| format!("the vehicle '{}'", options.vehicle))?;
            let built = yawlab_controllers::build_copyable(name, &vehicle, parameters)
                .with_context(|| format!("the controller '{name}'"))?;
            hash.feed(name.as_bytes());
            hash.feed(toml::to_string(parameters)?.as_bytes());
            Some((
                ControllerConfig {
                    name: name.clone(),
                    parameters: parameters.clone(),
                },
                built.rate_hz(),
            ))
        }
    };
    hash.feed(env!("CARGO_PKG_VERSION").as_bytes());
    let token = hash.guid();
    let config = toml::to_string(&Config {
        token: token.clone(),
        vehicle: "vehicle.toml".into(),
        controller: controller.as_ref().map(|(c, _)| c.clone()),
    })?;
    let info = match &controller {
        None => DescriptionInfo {
            model_name: format!("yawlab plant: {}", params.name),
            description: format!(
                "yawlab's four-wheel vehicle on Magic Formula tires ({}), ISO 8855 axes, SI \
                 units, fixed 1 ms plant step (RK4)",
                params.name
            ),
            token: token.clone(),
            stop_time_s: options.stop_time_s,
            step_s: crate::plant::PLANT_STEP_S,
            fixed_internal_step_s: Some(crate::plant::PLANT_STEP_S),
            can_get_state: true,
            variables: crate::variables::variables(),
        },
        Some((c, rate_hz)) => DescriptionInfo {
            model_name: format!("yawlab controller: {} for {}", c.name, params.name),
            description: format!(
                "yawlab's '{}' stability controller for {}, discrete time at {rate_hz} Hz \
                 (the default experiment's step) with direct feed-through: inputs named as \
                 the harness's sensor and driver signals, outputs as its per-wheel commands",
                c.name, params.name
            ),
            token: token.clone(),
            stop_time_s: options.stop_time_s,
            step_s: 1.0 / rate_hz,
            fixed_internal_step_s: None,
            can_get_state: false,
            variables: crate::controller_model::variables(),
        },
    };
    let description = model_description(options.version, &info);
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        ("modelDescription.xml".into(), description.into_bytes()),
        (
            format!(
                "binaries/{}/{MODEL_IDENTIFIER}.so",
                options.version.platform()
            ),
            library,
        ),
        (format!("resources/{CONFIG_FILE}"), config.into_bytes()),
        ("resources/vehicle.toml".into(), vehicle_toml.into_bytes()),
    ];
    for (name, bytes) in tires {
        entries.push((format!("resources/{name}"), bytes));
    }
    let partial = out.with_extension("fmu.partial");
    let file = std::fs::File::create(&partial)
        .with_context(|| format!("cannot write {}", partial.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options_zip =
        SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in &entries {
        zip.start_file(name.as_str(), options_zip)?;
        zip.write_all(bytes)?;
    }
    zip.finish()?;
    std::fs::rename(&partial, out)
        .with_context(|| format!("cannot move {} to {}", partial.display(), out.display()))?;
    Ok(Exported {
        token,
        vehicle_name: params.name,
        files: entries.into_iter().map(|(n, _)| n).collect(),
    })
}

/// Two 64-bit FNV-1a hashes with different offsets, for a deterministic GUID-shaped token
/// (the same vehicle and version give the same token).
struct Fnv128([u64; 2]);

impl Default for Fnv128 {
    fn default() -> Self {
        Self([0xcbf2_9ce4_8422_2325, 0x6c62_272e_07bb_0142])
    }
}

impl Fnv128 {
    fn feed(&mut self, bytes: &[u8]) {
        for h in &mut self.0 {
            for b in bytes {
                *h ^= u64::from(*b);
                *h = h.wrapping_mul(0x0000_0100_0000_01b3);
            }
            // Lengths too, so "ab"+"c" and "a"+"bc" differ.
            *h ^= bytes.len() as u64;
            *h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    fn guid(&self) -> String {
        let [a, b] = self.0;
        format!(
            "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
            a >> 32,
            (a >> 16) & 0xffff,
            a & 0xffff,
            b >> 48,
            b & 0xffff_ffff_ffff
        )
    }
}
