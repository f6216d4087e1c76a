//! `hevsize init`: a complete, commented starting spec for a user's own vehicle, written from one
//! of the shipped vehicles with its fuel map beside it, so that it validates and runs wherever
//! it is written. Nothing that exists is replaced.

use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use super::Failure;
use crate::cli::{InitArgs, InitKind};

const PHEV_SPEC: &str = include_str!("../../vehicles/p2_phev.toml");
const MHEV_SPEC: &str = include_str!("../../vehicles/p2_mhev.toml");

/// The data files the shipped specs cite, by their path beside the spec.
const DATA: [(&str, &[u8]); 3] = [
    (
        "data/engine_om611_fuel_gps.csv",
        include_bytes!("../../vehicles/data/engine_om611_fuel_gps.csv"),
    ),
    (
        "data/engine_om611_full_load.csv",
        include_bytes!("../../vehicles/data/engine_om611_full_load.csv"),
    ),
    (
        "data/README.md",
        include_bytes!("../../vehicles/data/README.md"),
    ),
];

/// What a user must revisit when changing the numbers the others derive from.
const HEADER: &str = "\
# Written by `hevsize init` from the shipped SOURCE: a starting point for your own vehicle.
# Check it with `hevsize validate --vehicle FILE`. When you change a number, revisit the ones
# derived from it:
# - body.rotating_inertia_kg_m2 scales with the mass and the wheel radius (WLTP's 3 % allowance:
#   0.03 * mass_kg * wheel_radius_m^2);
# - engine.torque_scale and engine.max_power_kw scale the OM611 map in data/ to your engine;
# - battery: cells_in_series (or pack_voltage_v) sets the voltage class, pack_capacity_kwh the
#   strings in parallel; the C-rates and soc_min/soc_max belong to the cell; grid_chargeable
#   says whether it is charged from the mains (`capacity` warns when false, assumes so when absent);
# - motor: the peak torque and base speed set the rated power; capacity and power size them anew;
# - ecms.hysteresis thresholds must lie inside the battery's SoC window;
# - every comment says where its number came from: keep them true for yours.
";

pub fn run(args: &InitArgs) -> Result<(), Failure> {
    let (source, spec) = match args.from {
        InitKind::Phev => ("vehicles/p2_phev.toml", PHEV_SPEC),
        InitKind::Mhev => ("vehicles/p2_mhev.toml", MHEV_SPEC),
    };
    let dir = match args.out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let header = HEADER
        .replace("SOURCE", source)
        .replace("FILE", &args.out.display().to_string());
    let text = format!("{header}{spec}");
    // Refuse before writing anything: no half-initialised directory.
    if args.out.exists() {
        return Err(exists(&args.out));
    }
    for (name, bytes) in DATA {
        let path = dir.join(name);
        if path.exists() && !holds(&path, bytes) {
            return Err(exists(&path));
        }
    }
    // The directories init makes, deepest first, to take back if it fails.
    let made_dirs: Vec<PathBuf> = dir
        .join("data")
        .ancestors()
        .take_while(|d| !d.as_os_str().is_empty() && !d.exists())
        .map(Path::to_path_buf)
        .collect();
    let mut created = Vec::new();
    let written = DATA
        .iter()
        .map(|(name, bytes)| (dir.join(name), *bytes))
        .chain([(args.out.clone(), text.as_bytes())])
        .try_for_each(|(path, bytes)| {
            if write_new(&path, bytes)? {
                created.push(path);
            }
            Ok::<_, Failure>(())
        });
    if let Err(e) = written {
        // A failed init (a full disk) takes back what it wrote, and only that.
        for path in created {
            let _ = fs::remove_file(path);
        }
        for made in made_dirs {
            let _ = fs::remove_dir(made);
        }
        return Err(e);
    }
    outln!(
        "wrote {} (from {source}) and its data/ beside it; next: hevsize validate --vehicle {}",
        args.out.display(),
        args.out.display()
    );
    Ok(())
}

/// Whether `path` is a regular file holding `bytes`, read as a spec is (every file init writes,
/// the spec and its data, is a few kB, far below a spec's limit), never blocking on a FIFO
/// (`hevsize::input`).
fn holds(path: &Path, bytes: &[u8]) -> bool {
    hevsize::input::read_bytes(path, hevsize::input::Kind::Spec).is_ok_and(|there| there == bytes)
}

fn exists(path: &Path) -> Failure {
    Failure::Usage(format!(
        "{} exists: hevsize init never replaces a file; choose another --out",
        path.display()
    ))
}

/// Writes `bytes` to `path` unless an identical file is there, never replacing another: the
/// bytes go to a temporary file first, then a hard link puts them in place in one step, which
/// fails rather than overwrite. Whether it wrote the file.
fn write_new(path: &Path, bytes: &[u8]) -> Result<bool, Failure> {
    if holds(path, bytes) {
        return Ok(false);
    }
    let fail = |e: std::io::Error| Failure::Usage(format!("cannot write {}: {e}", path.display()));
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        fs::create_dir_all(parent).map_err(fail)?;
    }
    let name = path
        .file_name()
        .map_or_else(|| "spec".into(), |n| n.to_string_lossy().into_owned());
    let (temp, file) = temporary(path, &name).map_err(fail)?;
    // The temporary goes whatever happens: a full disk leaves nothing behind.
    let linked = (&file)
        .write_all(bytes)
        .and_then(|()| fs::hard_link(&temp, path));
    drop(file);
    let _ = fs::remove_file(&temp);
    match linked {
        Ok(()) => Ok(true),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Err(exists(path)),
        Err(e) => Err(fail(e)),
    }
}

/// A new temporary file beside `path`, `.NAME.init-<pid>-<n>`, created exclusively: never a
/// file or a symbolic link that is there already.
fn temporary(path: &Path, name: &str) -> std::io::Result<(PathBuf, fs::File)> {
    let mut n = 0;
    loop {
        let temp = path.with_file_name(format!(".{name}.init-{}-{n}", std::process::id()));
        match fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temp)
        {
            Ok(file) => return Ok((temp, file)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && n < 100 => n += 1,
            Err(e) => return Err(e),
        }
    }
}
