//! Embeds the page of `fkin view` when it has been built (`web/dist`, made by
//! `npm ci && npm run build` in `web/`); without it the binary still builds
//! and `fkin view` says how to build the page.

use std::path::Path;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(fkin_web_assets)");
    let web = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../web");
    let dist = web.join("dist");
    let files = ["index.html", "app.js"];
    if files.iter().all(|f| dist.join(f).is_file()) {
        println!("cargo::rerun-if-changed={}", dist.display());
        println!("cargo::rustc-cfg=fkin_web_assets");
        println!(
            "cargo::rustc-env=FKIN_WEB_DIST={}",
            dist.canonicalize().unwrap_or(dist).display()
        );
    } else if dist.is_dir() {
        println!("cargo::rerun-if-changed={}", dist.display());
    } else {
        // Notice when `npm run build` creates the folder.
        println!(
            "cargo::rerun-if-changed={}",
            web.join("package.json").display()
        );
        println!("cargo::rerun-if-changed={}", web.display());
    }
}
