//! Mesh and texture URIs → files, without ROS: `package://NAME/PATH` through
//! package folders (`--package-path`, `ROS_PACKAGE_PATH`,
//! `AMENT_PREFIX_PATH`), `file://PATH`, and paths relative to the URDF's
//! folder.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use super::document::{Document, Geometry};
use super::{Location, Warning, WarningKind};

/// Folders searched below a package folder for a `package.xml`.
const CRAWL_DEPTH: usize = 6;
/// Folders looked at, at most, below one package folder.
const CRAWL_FOLDERS: usize = 20_000;

/// The packages found below each package folder crawled so far.
type Crawled = Vec<(PathBuf, Vec<(String, PathBuf)>)>;
static CRAWLED: std::sync::Mutex<Crawled> = std::sync::Mutex::new(Vec::new());

/// The folder of package `name` found below `dir` as rospack and colcon
/// find packages: a folder whose `package.xml` names it, at most six
/// levels down, not inside another package nor in a hidden folder or one
/// holding `CATKIN_IGNORE`, `COLCON_IGNORE` or `AMENT_IGNORE` (for a
/// workspace's `src` with its repositories, and folders not named as their
/// package). Each folder is crawled once per process.
pub fn crawled_package(dir: &Path, name: &str) -> Option<PathBuf> {
    let mut crawled = CRAWLED.lock().ok()?;
    if !crawled.iter().any(|(d, _)| d == dir) {
        let found = crawl(dir);
        crawled.push((dir.to_path_buf(), found));
    }
    crawled
        .iter()
        .find(|(d, _)| d == dir)
        .and_then(|(_, found)| found.iter().find(|(n, _)| n == name))
        .map(|(_, p)| p.clone())
}

/// The `(name, folder)` of the packages below `dir`.
fn crawl(dir: &Path) -> Vec<(String, PathBuf)> {
    let mut found = Vec::new();
    let mut queue = std::collections::VecDeque::from([(dir.to_path_buf(), 0usize)]);
    let mut seen = 0usize;
    while let Some((d, depth)) = queue.pop_front() {
        seen += 1;
        if seen > CRAWL_FOLDERS {
            break;
        }
        if ["CATKIN_IGNORE", "COLCON_IGNORE", "AMENT_IGNORE"]
            .iter()
            .any(|f| d.join(f).exists())
        {
            continue;
        }
        if let Some(name) = package_name(&d.join("package.xml")) {
            found.push((name, d));
            continue;
        }
        if depth >= CRAWL_DEPTH {
            continue;
        }
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        let mut subs: Vec<PathBuf> = entries
            .filter_map(Result::ok)
            .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .collect();
        // The same order on every file system.
        subs.sort();
        queue.extend(subs.into_iter().map(|p| (p, depth + 1)));
    }
    found
}

/// The `<name>` of a package.xml (read up to 1 MiB), if it has one.
fn package_name(path: &Path) -> Option<String> {
    let f = std::fs::File::open(path).ok()?;
    let mut text = String::new();
    std::io::Read::read_to_string(&mut std::io::Read::take(f, 1 << 20), &mut text).ok()?;
    let doc = roxmltree::Document::parse(&text).ok()?;
    let name = doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("name"))?
        .text()?
        .trim()
        .to_string();
    (!name.is_empty()).then_some(name)
}

/// Where to look for `package://` resources and relative paths.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Resolver {
    /// The URDF's folder, for relative paths.
    pub base_dir: Option<PathBuf>,
    /// Folders that contain packages (`DIR/NAME/...`) or are one (`DIR` named `NAME`).
    pub package_paths: Vec<PathBuf>,
}

impl Resolver {
    /// A resolver for a URDF file at `urdf_path`, with the given package
    /// folders searched first, then `ROS_PACKAGE_PATH` and the `share`
    /// folders of `AMENT_PREFIX_PATH`.
    pub fn new(urdf_path: Option<&Path>, package_paths: &[PathBuf]) -> Self {
        let mut paths = package_paths.to_vec();
        let split = |v: std::ffi::OsString| -> Vec<PathBuf> { std::env::split_paths(&v).collect() };
        if let Some(v) = std::env::var_os("ROS_PACKAGE_PATH") {
            paths.extend(split(v));
        }
        if let Some(v) = std::env::var_os("AMENT_PREFIX_PATH") {
            paths.extend(split(v).into_iter().map(|p| p.join("share")));
        }
        paths.retain(|p| !p.as_os_str().is_empty());
        Resolver {
            base_dir: urdf_path.and_then(|p| p.parent()).map(Path::to_path_buf),
            package_paths: paths,
        }
    }

    /// The file a URI names.
    ///
    /// # Errors
    /// Why it could not be found, in words.
    pub fn resolve(&self, uri: &str) -> Result<PathBuf, String> {
        if let Some(rest) = uri.strip_prefix("package://") {
            // `package:///NAME/...` (three slashes) is read as `package://NAME/...`.
            let rest = rest.trim_start_matches('/');
            let (name, path) = rest.split_once('/').unwrap_or((rest, ""));
            if name.is_empty() {
                return Err("no package name".into());
            }
            if self.package_paths.is_empty() {
                return Err(format!(
                    "package '{name}': no package folders (give --package-path DIR)"
                ));
            }
            for dir in &self.package_paths {
                let mut candidates = vec![dir.join(name).join(path)];
                if dir.file_name().is_some_and(|f| f == name) {
                    candidates.push(dir.join(path));
                }
                if let Some(c) = candidates.into_iter().find(|c| c.is_file()) {
                    return Ok(c);
                }
            }
            // As rospack finds packages: by the name in a package.xml below.
            for dir in &self.package_paths {
                if let Some(p) = crawled_package(dir, name) {
                    let c = p.join(path);
                    if c.is_file() {
                        return Ok(c);
                    }
                }
            }
            return Err(format!("not in the package folders of '{name}'"));
        }
        let path = match uri.strip_prefix("file://") {
            Some(p) => PathBuf::from(p),
            None if uri.contains("://") => {
                return Err("unsupported URI scheme".into());
            }
            None => match &self.base_dir {
                Some(base) if Path::new(uri).is_relative() => base.join(uri),
                _ => PathBuf::from(uri),
            },
        };
        if path.is_file() {
            Ok(path)
        } else {
            Err(format!("no file {}", path.display()))
        }
    }

    /// Checks every mesh and texture of `doc`; one warning lists the
    /// missing files (each once), pointing at the first.
    pub fn check<'a>(&self, doc: &'a Document, text: &str, file: &str) -> Option<Warning> {
        let mut missing: Vec<(String, String)> = Vec::new();
        // Each URI is looked up once; a set keeps 10^5 meshes linear.
        let mut seen: HashSet<&str> = HashSet::new();
        let mut first = None;
        let mut check = |uri: &'a str, at: usize| {
            if uri.is_empty() || !seen.insert(uri) {
                return;
            }
            if let Err(why) = self.resolve(uri) {
                first.get_or_insert(at);
                missing.push((uri.to_string(), why));
            }
        };
        for l in &doc.links {
            for v in &l.visuals {
                if let Geometry::Mesh {
                    filename, offset, ..
                } = &v.geometry
                {
                    check(filename, *offset);
                }
                if let Some(t) = v.material.as_ref().and_then(|m| m.texture.as_ref()) {
                    check(t, v.offset);
                }
            }
            for c in &l.collisions {
                if let Geometry::Mesh {
                    filename, offset, ..
                } = &c.geometry
                {
                    check(filename, *offset);
                }
            }
        }
        for m in &doc.materials {
            if let Some(t) = &m.texture {
                check(t, m.offset);
            }
        }
        let at = first?;
        let location: Location = super::LineIndex::new(text).locate(file, at);
        Some(Warning {
            location,
            kind: WarningKind::UnresolvedResources(missing),
        })
    }
}
