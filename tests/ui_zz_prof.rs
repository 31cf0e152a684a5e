mod ui_support;
use std::time::Instant;
use eframe::egui;
use ossa::app::action::Action;
use ossa::model::edit::EditCommand;

fn measure(h: &mut egui_kittest::Harness<'static, ossa::app::OssaApp>, label: &str) {
    let knee = ui_support::dof(h.state(), "knee_l.angle");
    let mut times = Vec::new();
    let mut tess = Vec::new();
    for i in 0..200 {
        let t = i as f64 / 60.0;
        h.state_mut().queue(Action::Edit(EditCommand::SetCoordinate { dof: knee, value: 0.8 + 0.6 * t.sin(), clamp: true }));
        let s = Instant::now();
        h.step();
        let m = Instant::now();
        let shapes = h.output().shapes.clone();
        let p = h.ctx.tessellate(shapes, 1.0);
        assert!(!p.is_empty());
        if i >= 20 { times.push((m - s).as_secs_f64() * 1e3); tess.push(m.elapsed().as_secs_f64() * 1e3); }
    }
    times.sort_by(f64::total_cmp); tess.sort_by(f64::total_cmp);
    println!("{label:30}: step median {:.3} ms, tessellate median {:.3} ms", times[times.len() / 2], tess[tess.len() / 2]);
}

#[test]
fn prof() {
    let mut h = ui_support::humanoid();
    measure(&mut h, "all");
    h.key_press(egui::Key::N); h.run();
    measure(&mut h, "no coordinates");
    h.key_press(egui::Key::T); h.run();
    measure(&mut h, "no coordinates, no tree");
    h.key_press(egui::Key::N); h.run();
    measure(&mut h, "coordinates only (no tree)");
}
