//! `[shading] literal`: the slide's code as written, against vkshade's guarded code, on the
//! hazards of `vkshade sheet robustness`.

use crate::common;

use vkshade::Frame;

/// The robustness sheet's cells, rendered: the slide's four hazards, then vkshade's.
fn cells() -> Option<(vkshade::sheet::Sheet, Vec<Frame>)> {
    let mut renderer = common::renderer()?;
    let sheet = vkshade::sheet::robustness();
    let frames = sheet.render_cells(&mut renderer).expect("render");
    common::assert_validation_clean(&renderer.validation_log());
    Some((sheet, frames))
}

fn brightest(frame: &Frame) -> u8 {
    frame.rgb().into_iter().max().unwrap()
}

#[test]
fn the_slide_leaks_specular_where_vkshade_does_not() {
    let Some((sheet, frames)) = cells() else { return };
    let (slide, guarded) = (&frames[0], &frames[4]);
    assert!(sheet.cells[0].scene.shading.literal && !sheet.cells[4].scene.shading.literal);
    // The light is behind the sphere: vkshade's side facing the eye is unlit, as the twin's.
    common::check_against_twin(&sheet.cells[4].scene, guarded, 2);
    assert!(brightest(guarded) < 40, "vkshade lit the far side: {}", brightest(guarded));
    assert!(brightest(slide) > 100, "the slide's rim is missing: {}", brightest(slide));
}

#[test]
fn the_slides_acos_loses_a_tiny_cone() {
    let Some((_, frames)) = cells() else { return };
    let (slide, guarded) = (&frames[2], &frames[6]);
    let (w, h) = (slide.width(), slide.height());
    // vkshade: lit at the cone's axis, dark in the corners; the slide: lit everywhere.
    assert!(guarded.pixel(w / 2, h / 2).unwrap()[0] > 200 && guarded.pixel(2, 2).unwrap()[0] < 10, "{:?} {:?}", guarded.pixel(w / 2, h / 2).unwrap(), guarded.pixel(2, 2).unwrap());
    assert!(slide.pixel(2, 2).unwrap()[0] > 200, "{:?}", slide.pixel(2, 2).unwrap());
}

#[test]
fn the_slide_as_written_has_no_reference_and_renders_with_a_note() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = common::scene_path("spot_inner_outer.toml");
    let out = common::vkshade(dir.path(), &["reference", scene.to_str().unwrap(), "--literal", "-o", "r.png"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(common::stderr(&out).contains("has no reference"), "{}", common::stderr(&out));
    assert!(!dir.path().join("r.png").exists());
    let out = common::vkshade(dir.path(), &["render", scene.to_str().unwrap(), "--literal", "--plan", "-o", "l.png"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("literal    the slide's code as written"), "{stdout}");
    let out = common::vkshade(dir.path(), &["sheet", "robustness", "-o", "sheets"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let sheet = image::open(dir.path().join("sheets/robustness.png")).unwrap();
    assert_eq!((sheet.width(), sheet.height()), (4 * 248 + 8, 32 + 2 * (240 + 32)));
}
