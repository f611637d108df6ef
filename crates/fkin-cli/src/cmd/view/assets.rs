//! The page's files, embedded at build time from `web/dist` when it was
//! built (see build.rs).

/// Whether the page was built and embedded.
pub const BUILT: bool = cfg!(fkin_web_assets);

/// The one line that says how to build the page.
pub const NOT_BUILT: &str = "the viewer page was not built into this binary: run `npm ci --prefix web && npm run build --prefix web` in the repository, then `cargo build` again (serving the JSON API only)";

/// The paths the page is served at, built or not.
pub const PAGE: &[&str] = &["/", "/index.html", "/app.js"];

/// `(path, content type, bytes)` of each embedded file; `/` serves `index.html`.
#[cfg(fkin_web_assets)]
pub const FILES: &[(&str, &str, &[u8])] = &[
    (
        "/index.html",
        "text/html; charset=utf-8",
        include_bytes!(concat!(env!("FKIN_WEB_DIST"), "/index.html")),
    ),
    (
        "/app.js",
        "text/javascript; charset=utf-8",
        include_bytes!(concat!(env!("FKIN_WEB_DIST"), "/app.js")),
    ),
];

/// No page: only the API is served.
#[cfg(not(fkin_web_assets))]
pub const FILES: &[(&str, &str, &[u8])] = &[];

/// The embedded file for a request path.
pub fn get(path: &str) -> Option<(&'static str, &'static [u8])> {
    let path = if path == "/" { "/index.html" } else { path };
    FILES
        .iter()
        .find(|(p, _, _)| *p == path)
        .map(|(_, t, b)| (*t, *b))
}
