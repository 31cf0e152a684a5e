mod ui_support;
use egui_kittest::Harness;
use ossa::app::{AppConfig, OssaApp};

#[test]
fn shot() {
    let mut h: Harness<'static, OssaApp> = Harness::builder().with_size(ui_support::SIZE).wgpu().build_eframe(|cc| OssaApp::from_creation_context(cc, AppConfig::default()));
    h.run();
    let img = h.render().expect("render");
    img.save("/tmp/ui_shot.png").expect("save");
}
