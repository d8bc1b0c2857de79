//! `doodle check` and `doodle blender-addon`: an exported file read back (and by Blender), and
//! the add-on that imports sketches into Blender.

use crate::out::Failure;
use motion_doodles::check::Blender;

pub(super) fn check_command(
    file: &std::path::Path,
    json: bool,
    blender: Option<&Blender>,
) -> Result<(), Failure> {
    let (report, b) = motion_doodles::check::run(file, blender)
        .map_err(|e| Failure::new("check", format!("{}: {e}", file.display())))?;
    let shown = file.display().to_string();
    let failure = (!report.problems.is_empty()).then(|| {
        let message =
            format!("{shown}: {} problem(s), the first: {}", report.problems.len(), report.problems[0]);
        Failure { code: "check", message, printed: json }
    });
    if json {
        let mut doc = report.to_json(&shown);
        if let Some(b) = &b {
            doc["blender"] = serde_json::json!({
                "version": b.version,
                "bones": b.bones.len(),
                "action": b.action,
                "frame_range": b.frame_range.map(|r| [r.0, r.1]),
                "times": b.times,
                "worst_mm": b.worst_mm,
            });
        }
        // A failed check is still one document: the report, with the contract's `error`.
        if let Some(f) = &failure {
            doc["error"] = serde_json::json!({ "code": f.code, "message": f.message });
        }
        say!("{}", serde_json::to_string_pretty(&doc).expect("reports serialize"));
    } else {
        say!(
            "{shown}: {} joints, {} triangles, animation {:?} {:.3} s, {} channels, {} keys, {} segments",
            report.joints,
            report.triangles,
            report.animation,
            report.duration,
            report.channels,
            report.keys,
            report.segments
        );
        if let Some(b) = &b {
            say!(
                "  blender {}: {} bones, action {:?}, frames {:?}, posed joints within {:.3} mm at {} times",
                b.version,
                b.bones.len(),
                b.action,
                b.frame_range,
                b.worst_mm,
                b.times.len()
            );
        }
        for p in &report.problems {
            say!("  problem: {p}");
        }
    }
    failure.map_or(Ok(()), Err)
}

pub(super) fn addon_command(output: &std::path::Path) -> Result<(), Failure> {
    doodle_export::write_atomic(output, &motion_doodles::addon::zip())
        .map_err(|e| Failure::new("io", format!("{}: cannot write: {e}", output.display())))?;
    say!(
        "{}: the Motion Doodles add-on for Blender 3.4 to 5.x (Edit > Preferences > Add-ons > Install from Disk)",
        output.display()
    );
    Ok(())
}
