//! `vkshade reference` (the f64 twin as a command) and `vkshade compare` (the golden tests'
//! comparison as a command): the twin's image against the GPU's, and compare's figures, exit
//! codes and difference image on images whose differences are known.

use crate::common;

use std::path::Path;

use vkshade::compare::{Comparison, Tolerance};
use vkshade::Frame;

fn scenes() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes"))
}

fn stdout(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn the_twins_image_matches_the_gpus_in_8_bits_and_in_float() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = scenes().join("attenuation.toml");
    let scene = scene.to_str().unwrap();
    for (gpu, twin) in [("gpu.png", "twin.png"), ("gpu.exr", "twin.exr")] {
        let out = common::vkshade(dir.path(), &["render", scene, "-o", gpu]);
        assert!(out.status.success(), "{}", common::stderr(&out));
        let out = common::vkshade(dir.path(), &["reference", scene, "-o", twin]);
        assert!(out.status.success(), "{}", common::stderr(&out));
        assert!(stdout(&out).contains("the f64 twin at pixel centres"), "{}", stdout(&out));
        let out = common::vkshade(dir.path(), &["compare", gpu, twin]);
        assert!(out.status.success(), "{gpu} against {twin}: {}{}", stdout(&out), common::stderr(&out));
        let (a, b) = (vkshade::compare::open(&dir.path().join(gpu)).unwrap(), vkshade::compare::open(&dir.path().join(twin)).unwrap());
        assert_eq!(a.is_float(), gpu.ends_with(".exr"));
        let comparison = Comparison::of(&a, &b, Tolerance::GOLDEN).unwrap();
        // Interior pixels are within rounding; only silhouette pixels may go either way.
        assert!(comparison.mean < 0.05, "{gpu}: {comparison}");
        assert!(comparison.differing_share() < 0.001, "{gpu}: {comparison}");
    }
}

/// Two frames whose differences are set by hand: every figure follows from them.
#[test]
fn the_comparisons_figures_are_those_of_the_differences() {
    let (w, h) = (10u32, 10u32);
    let base: Vec<u8> = (0..w * h).flat_map(|i| [(i % 200) as u8, 50, 100, 255]).collect();
    let mut other = base.clone();
    other[0] += 3; // pixel 0: red off by 3 steps
    other[4 * 7 + 1] += 1; // pixel 7: green off by 1
    other[4 * 42 + 2] -= 10; // pixel 42: blue off by 10
    let (a, b) = (Frame::from_rgba8(w, h, base.clone()).unwrap(), Frame::from_rgba8(w, h, other).unwrap());
    let c = Comparison::of(&a, &b, Tolerance::GOLDEN).unwrap();
    assert_eq!(c.max, 10.0);
    assert!((c.mean - 14.0 / 100.0).abs() < 1e-12, "{c}");
    assert!((c.rmse - (110.0f64 / 300.0).sqrt()).abs() < 1e-12, "{c}");
    assert_eq!(c.differing, 2, "3 and 10 steps are over 2, 1 is not");
    assert!(!c.matches(), "2 of 100 pixels is over 0.1 %");
    assert!(Comparison::of(&a, &b, Tolerance { steps: 2.0, differing: 0.02 }).unwrap().matches());
    let difference = c.difference_image();
    assert_eq!(difference.pixel(0, 0).unwrap(), [48, 0, 0, 255]);
    assert_eq!(difference.pixel(2, 4).unwrap(), [0, 0, 160, 255]);
    assert_eq!(difference.pixel(5, 5).unwrap(), [0, 0, 0, 255]);
    let same = Comparison::of(&a, &Frame::from_rgba8(w, h, base).unwrap(), Tolerance::GOLDEN).unwrap();
    assert_eq!((same.max, same.differing, same.flip), (0.0, 0, Some(0.0)));
    assert!(same.psnr_db().is_infinite() && same.matches());
    let small = Frame::from_rgba8(5, 5, vec![0; 100]).unwrap();
    assert!(matches!(Comparison::of(&a, &small, Tolerance::GOLDEN), Err(vkshade::Error::Incomparable { .. })));
}

#[test]
fn compare_exits_0_on_a_match_1_on_a_difference_and_2_on_what_it_cannot_compare() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, w: u32, h: u32, f: &dyn Fn(u32) -> [u8; 4]| {
        Frame::from_rgba8(w, h, (0..w * h).flat_map(f).collect()).unwrap().save(&dir.path().join(name)).unwrap();
    };
    write("a.png", 64, 48, &|i| [(i % 256) as u8, 128, 7, 255]);
    write("a-copy.png", 64, 48, &|i| [(i % 256) as u8, 128, 7, 255]);
    write("b.png", 64, 48, &|i| [(i % 256) as u8, if i < 300 { 140 } else { 128 }, 7, 255]);
    write("small.png", 8, 8, &|_| [0, 0, 0, 255]);
    let run = |args: &[&str]| common::vkshade(dir.path(), &[&["compare"], args].concat());

    let same = run(&["a.png", "a-copy.png"]);
    assert_eq!(same.status.code(), Some(0), "{}", common::stderr(&same));
    assert!(stdout(&same).contains("mean 0.00, max 0,") && stdout(&same).ends_with(": match\n"), "{}", stdout(&same));

    let differ = run(&["a.png", "b.png", "-o", "diff.png"]);
    assert_eq!(differ.status.code(), Some(1), "{}", common::stderr(&differ));
    assert!(stdout(&differ).contains("max 12,") && stdout(&differ).contains("300 pixels (9.766 %) over 2 steps"), "{}", stdout(&differ));
    assert!(common::stderr(&differ).contains("the images differ"), "{}", common::stderr(&differ));
    let diff = image::open(dir.path().join("diff.png")).unwrap().to_rgba8();
    assert_eq!(diff.get_pixel(0, 0).0, [0, 192, 0, 255], "12 steps of green, times 16");
    assert_eq!(diff.get_pixel(63, 47).0, [0, 0, 0, 255]);
    // A looser tolerance lets the same difference pass.
    assert_eq!(run(&["a.png", "b.png", "--tolerance", "12"]).status.code(), Some(0));
    assert_eq!(run(&["a.png", "b.png", "--differing", "10"]).status.code(), Some(0));

    for (args, needle) in [
        (vec!["a.png", "small.png"], "64x48 and 8x8"),
        (vec!["a.png", "missing.png"], "missing.png"),
        (vec!["a.png", "b.png", "-o", "a.png"], "a.png"),
        (vec!["a.png", "b.png", "--tolerance=-1"], "8-bit steps"),
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", common::stderr(&out));
        assert!(common::stderr(&out).contains(needle), "{args:?}: {}", common::stderr(&out));
    }
    // The input named as the difference image is untouched.
    assert_eq!(image::open(dir.path().join("a.png")).unwrap().to_rgba8().get_pixel(1, 0).0, [1, 128, 7, 255]);
}

/// docs/commands.md shows `compare` of a render and its twin: the lines it prints are these.
#[test]
fn the_command_references_compare_lines_are_what_compare_prints() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scene = scenes().join("spot_inner_outer.toml");
    let scene = scene.to_str().unwrap();
    for args in [vec!["render", scene, "-o", "spot.png"], vec!["render", scene, "-o", "spot4.png", "--samples", "4"], vec!["reference", scene, "-o", "spot-twin.png"]] {
        let out = common::vkshade(dir.path(), &args);
        assert!(out.status.success(), "{args:?}: {}", common::stderr(&out));
    }
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/commands.md")).unwrap();
    for args in [vec!["compare", "spot.png", "spot-twin.png", "-o", "spot-difference.png"], vec!["compare", "spot4.png", "spot-twin.png"]] {
        let out = common::vkshade(dir.path(), &args);
        assert!(out.status.success(), "{args:?}: {}", common::stderr(&out));
        let line = stdout(&out);
        assert!(readme.contains(&format!("$ vkshade {}\n{line}", args.join(" "))), "docs/commands.md does not show:\n$ vkshade {}\n{line}", args.join(" "));
    }
}
