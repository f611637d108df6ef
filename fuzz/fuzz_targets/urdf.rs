//! URDF text: parse; whatever is accepted must write, read back as the same
//! document (positions aside), build and evaluate.
#![no_main]

use fkin::urdf::{self, writer, ModelOptions};
use libfuzzer_sys::fuzz_target;

fn strip(mut d: urdf::Document) -> urdf::Document {
    d.offset = 0;
    for l in &mut d.links {
        l.offset = 0;
        if let Some(i) = &mut l.inertial {
            i.offset = 0;
        }
        for v in &mut l.visuals {
            v.offset = 0;
            if let urdf::Geometry::Mesh { offset, .. } = &mut v.geometry {
                *offset = 0;
            }
            if let Some(m) = &mut v.material {
                m.offset = 0;
            }
        }
        for c in &mut l.collisions {
            c.offset = 0;
            if let urdf::Geometry::Mesh { offset, .. } = &mut c.geometry {
                *offset = 0;
            }
        }
    }
    for m in &mut d.materials {
        m.offset = 0;
    }
    for j in &mut d.joints {
        (j.offset, j.parent_at, j.child_at, j.origin_at) = (0, 0, 0, 0);
        if let Some(l) = &mut j.limit {
            l.offset = 0;
        }
        if let Some(m) = &mut j.mimic {
            m.at = 0;
        }
    }
    d
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match urdf::parse(text, "fuzz.urdf") {
        Err(e) => {
            let _ = e.with_source();
        }
        Ok(parsed) => {
            let written = writer::to_urdf(&parsed.document).expect("an accepted document writes");
            let again = urdf::parse(&written, "again.urdf").expect("what is written reads back");
            assert_eq!(strip(parsed.document.clone()), strip(again.document));
            for options in [ModelOptions::default(), ModelOptions::floating()] {
                if let Ok(model) = parsed.model(&options) {
                    let mut data = fkin::Data::new(&model);
                    for q in fkin::random::configurations(&model, 2, 1) {
                        let _ = fkin::forward_kinematics_frames(&model, &mut data, &q);
                    }
                }
            }
        }
    }
});
