//! The mesh files the viewer may serve: exactly those the loaded URDF's
//! visuals reference, after `package://` resolution, each under a number
//! (`/mesh/N.EXT`). A request names a number, never a path, so `..`,
//! absolute paths and encoded separators cannot reach anything else; a
//! referenced file whose real path (symlinks followed) lies outside the
//! package folders and the URDF's folder is not served.

use std::path::{Path, PathBuf};

use fkin::urdf::resources::Resolver;

/// The mesh formats the page reads.
pub const FORMATS: &[&str] = &["stl", "dae", "obj"];

/// Largest mesh file served.
const MAX_BYTES: u64 = 512 << 20;

/// One servable file.
#[derive(Debug)]
pub struct Mesh {
    /// Its real path.
    pub path: PathBuf,
    /// `stl`, `dae` or `obj`.
    pub format: &'static str,
}

/// The files referenced by the model, and the folders they must stay in.
#[derive(Debug, Default)]
pub struct Meshes {
    /// Servable files; the index is the number in `/mesh/N.EXT`.
    pub files: Vec<Mesh>,
    /// URIs already placed: `uri → index`.
    by_uri: Vec<(String, usize)>,
    /// Real paths of the package folders and the URDF's folder.
    roots: Vec<PathBuf>,
    resolver: Resolver,
}

impl Meshes {
    /// A table for a URDF at `urdf_path` with these package folders.
    pub fn new(urdf_path: Option<&Path>, package_paths: &[PathBuf]) -> Self {
        let resolver = Resolver::new(urdf_path, package_paths);
        let mut roots: Vec<PathBuf> = resolver
            .package_paths
            .iter()
            .chain(resolver.base_dir.iter())
            .filter_map(|p| {
                let p = if p.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    p
                };
                p.canonicalize().ok()
            })
            .collect();
        roots.dedup();
        Meshes {
            files: Vec::new(),
            by_uri: Vec::new(),
            roots,
            resolver,
        }
    }

    /// The URL of the file `uri` names, or why it is not served.
    pub fn add(&mut self, uri: &str) -> Result<String, String> {
        if let Some((_, i)) = self.by_uri.iter().find(|(u, _)| u == uri) {
            return Ok(self.url(*i));
        }
        let ext = Path::new(uri)
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default();
        let Some(format) = FORMATS.iter().find(|f| **f == ext) else {
            return Err(format!(
                "mesh '{uri}': the viewer reads STL, COLLADA (.dae) and OBJ files only"
            ));
        };
        let found = self
            .resolver
            .resolve(uri)
            .map_err(|why| format!("mesh '{uri}' not found: {why}"))?;
        let real = self.check(&found).ok_or_else(|| {
            format!(
                "mesh '{uri}' is not served: its real path lies outside the package folders \
                 and the URDF's folder, and in no ROS package (give --package-path for its folder)"
            )
        })?;
        self.files.push(Mesh { path: real, format });
        let i = self.files.len() - 1;
        self.by_uri.push((uri.to_string(), i));
        Ok(self.url(i))
    }

    fn url(&self, i: usize) -> String {
        format!("/mesh/{i}.{}", self.files[i].format)
    }

    /// The real path of `path` when it is a file inside one of the roots,
    /// or a mesh file (by its own extension) inside a ROS package: the
    /// files of a `colcon build --symlink-install` workspace are links into
    /// the source folders' packages. A link to any other file is not served.
    fn check(&self, path: &Path) -> Option<PathBuf> {
        let real = path.canonicalize().ok()?;
        if !real.is_file() {
            return None;
        }
        if self.roots.iter().any(|r| real.starts_with(r)) {
            return Some(real);
        }
        let ext = real
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default();
        let in_package = real
            .ancestors()
            .skip(1)
            .any(|d| d.join("package.xml").is_file());
        (FORMATS.contains(&ext.as_str()) && in_package).then_some(real)
    }

    /// The bytes and content type for a request path `/mesh/N.EXT`, or `None`
    /// (a 404) for anything else; the file's real path is checked again.
    pub fn read(&self, rest: &str) -> Option<(&'static str, Vec<u8>)> {
        let (num, ext) = rest.split_once('.')?;
        if num.is_empty()
            || !num.bytes().all(|b| b.is_ascii_digit())
            || num.len() > 9
            || (num.len() > 1 && num.starts_with('0'))
        {
            return None;
        }
        let mesh = self.files.get(num.parse::<usize>().ok()?)?;
        if ext != mesh.format {
            return None;
        }
        let real = self.check(&mesh.path)?;
        if real != mesh.path || std::fs::metadata(&real).ok()?.len() > MAX_BYTES {
            return None;
        }
        let bytes = std::fs::read(&real).ok()?;
        let kind = match mesh.format {
            "stl" => "model/stl",
            "dae" => "model/vnd.collada+xml",
            _ => "model/obj",
        };
        Some((kind, bytes))
    }
}
