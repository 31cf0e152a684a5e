//! The viewport's orbit camera: a turntable around a target point, perspective or orthographic.
//!
//! Conventions: right-handed, +Y up, meters, radians. `yaw = 0, pitch = 0` looks from +Z toward
//! −Z (the glTF "front"); positive yaw swings the eye toward +X; positive pitch raises it.
//! Projections use **reversed Z** with wgpu's depth range: the near plane maps to depth 1, the far
//! end (infinity for perspective) to depth 0, so the depth test is `Greater` and the clear value 0.
//! Screen coordinates are pixels (or points) with the origin at the top left and y pointing down.

use glam::camera::rh::{proj::directx, view::look_to_mat4};
use glam::{Mat4, Vec2, Vec3, Vec4Swizzles};
use serde::{Deserialize, Serialize};

/// Radians of yaw/pitch per pixel dragged when orbiting.
pub const ORBIT_RADIANS_PER_PIXEL: f32 = 0.008;
/// Factor the distance shrinks by for one wheel notch of zoom-in.
pub const ZOOM_FACTOR_PER_NOTCH: f32 = 1.15;
/// Smallest orbit distance in meters.
pub const MIN_DISTANCE: f32 = 1e-3;
/// Largest orbit distance in meters.
pub const MAX_DISTANCE: f32 = 1e5;
/// Extra room left around a framed bounding sphere (1.0 = touching the viewport edge).
pub const FRAME_MARGIN: f32 = 1.1;
/// Perspective near plane as a fraction of the orbit distance.
const NEAR_PER_DISTANCE: f32 = 1e-3;
/// Smallest perspective near plane in meters.
const MIN_NEAR: f32 = 1e-5;
/// Smallest half depth of the orthographic view volume in meters (it is centered on the eye).
const MIN_ORTHO_HALF_DEPTH: f32 = 100.0;
/// Orthographic half depth as a multiple of the orbit distance.
const ORTHO_HALF_DEPTH_PER_DISTANCE: f32 = 20.0;
/// Below this clip-space w a point counts as behind a perspective camera.
const MIN_CLIP_W: f32 = 1e-6;

/// A rectangle of the screen in pixels (or points): top-left corner and size, y pointing down.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewportRect {
    /// Top-left corner.
    pub min: Vec2,
    /// Width and height; both must be positive for projections to be meaningful.
    pub size: Vec2,
}

impl ViewportRect {
    /// A viewport at the origin with the given size.
    pub fn from_size(size: Vec2) -> Self {
        Self {
            min: Vec2::ZERO,
            size,
        }
    }

    /// Width divided by height, 1 for a degenerate rectangle.
    pub fn aspect(&self) -> f32 {
        aspect_of(self.size)
    }

    /// The center point.
    pub fn center(&self) -> Vec2 {
        self.min + 0.5 * self.size
    }

    /// Normalized device coordinates (x right, y up, both in −1..1) of a screen point.
    pub fn ndc_from_screen(&self, screen: Vec2) -> Vec2 {
        let size = self.size.max(Vec2::splat(f32::MIN_POSITIVE));
        let unit = (screen - self.min) / size;
        Vec2::new(2.0 * unit.x - 1.0, 1.0 - 2.0 * unit.y)
    }

    /// The screen point of normalized device coordinates (inverse of [`Self::ndc_from_screen`]).
    pub fn screen_from_ndc(&self, ndc: Vec2) -> Vec2 {
        self.min + Vec2::new(0.5 * (ndc.x + 1.0), 0.5 * (1.0 - ndc.y)) * self.size
    }
}

/// The six axis-aligned views of Blender's numpad (1, 3, 7 and with Ctrl the opposite side).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum StandardView {
    /// From +Z looking toward −Z (numpad 1).
    Front,
    /// From −Z looking toward +Z (Ctrl numpad 1).
    Back,
    /// From +X looking toward −X (numpad 3).
    Right,
    /// From −X looking toward +X (Ctrl numpad 3).
    Left,
    /// From +Y looking down, −Z up on screen (numpad 7).
    Top,
    /// From −Y looking up, +Z up on screen (Ctrl numpad 7).
    Bottom,
}

impl StandardView {
    /// The (yaw, pitch) in radians that produce this view.
    pub fn yaw_pitch(self) -> (f32, f32) {
        use std::f32::consts::{FRAC_PI_2, PI};
        match self {
            Self::Front => (0.0, 0.0),
            Self::Back => (PI, 0.0),
            Self::Right => (FRAC_PI_2, 0.0),
            Self::Left => (-FRAC_PI_2, 0.0),
            Self::Top => (0.0, FRAC_PI_2),
            Self::Bottom => (0.0, -FRAC_PI_2),
        }
    }
}

/// A turntable camera orbiting `target` at `distance`, persisted with the editor state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Camera {
    /// The point orbited around and zoomed toward, in world meters.
    pub target: Vec3,
    /// Rotation of the eye around +Y in radians; 0 puts the eye on +Z.
    pub yaw: f32,
    /// Elevation of the eye in radians, kept in −π/2..π/2.
    pub pitch: f32,
    /// Distance from the eye to the target in meters.
    pub distance: f32,
    /// Orthographic instead of perspective projection.
    pub orthographic: bool,
    /// Vertical field of view in radians; in orthographic mode it sets the visible height
    /// (`2 · distance · tan(fov_y / 2)`) so toggling the mode keeps the framing at the target.
    pub fov_y: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            target: Vec3::new(0.0, 0.9, 0.0),
            yaw: 35f32.to_radians(),
            pitch: 20f32.to_radians(),
            distance: 4.5,
            orthographic: false,
            fov_y: 40f32.to_radians(),
        }
    }
}

impl Camera {
    /// A copy with every field made usable: finite, pitch within ±π/2, distance within
    /// [`MIN_DISTANCE`]..[`MAX_DISTANCE`], field of view within 0.01..3 rad. Apply it to cameras
    /// read from files; the renderer applies it to every camera it is given.
    pub fn sanitized(&self) -> Self {
        use std::f32::consts::FRAC_PI_2;
        let default = Self::default();
        let finite_or =
            |value: f32, fallback: f32| if value.is_finite() { value } else { fallback };
        Self {
            target: if self.target.is_finite() {
                self.target
            } else {
                default.target
            },
            yaw: finite_or(self.yaw, default.yaw),
            pitch: finite_or(self.pitch, default.pitch).clamp(-FRAC_PI_2, FRAC_PI_2),
            distance: finite_or(self.distance, default.distance).clamp(MIN_DISTANCE, MAX_DISTANCE),
            orthographic: self.orthographic,
            fov_y: finite_or(self.fov_y, default.fov_y).clamp(0.01, 3.0),
        }
    }

    /// Unit vector from the target toward the eye.
    pub fn back(&self) -> Vec3 {
        let (sin_yaw, cos_yaw) = self.yaw.sin_cos();
        let (sin_pitch, cos_pitch) = self.pitch.sin_cos();
        Vec3::new(cos_pitch * sin_yaw, sin_pitch, cos_pitch * cos_yaw)
    }

    /// Unit viewing direction (from the eye toward the target).
    pub fn forward(&self) -> Vec3 {
        -self.back()
    }

    /// Unit screen-right direction in world space (horizontal, never degenerate).
    pub fn right(&self) -> Vec3 {
        let (sin_yaw, cos_yaw) = self.yaw.sin_cos();
        Vec3::new(cos_yaw, 0.0, -sin_yaw)
    }

    /// Unit screen-up direction in world space.
    pub fn up(&self) -> Vec3 {
        self.right().cross(self.forward())
    }

    /// The eye position in world meters.
    pub fn eye(&self) -> Vec3 {
        self.target + self.distance * self.back()
    }

    /// The view matrix: world coordinates to camera coordinates (camera looks down −Z).
    pub fn view_from_world(&self) -> Mat4 {
        look_to_mat4(self.eye(), self.forward(), self.up())
    }

    /// Half the visible height at the target's depth, in meters.
    pub fn half_height_at_target(&self) -> f32 {
        self.distance * (0.5 * self.fov_y).tan()
    }

    /// Distance from the eye to the perspective near plane in meters.
    pub fn near(&self) -> f32 {
        (self.distance * NEAR_PER_DISTANCE).max(MIN_NEAR)
    }

    /// Half depth of the orthographic view volume, which is centered on the eye.
    fn ortho_half_depth(&self) -> f32 {
        (self.distance * ORTHO_HALF_DEPTH_PER_DISTANCE).max(MIN_ORTHO_HALF_DEPTH)
    }

    /// The projection (reversed Z, depth in 0..1, NDC y up) for a viewport of the given aspect.
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        let aspect = sanitize_aspect(aspect);
        if self.orthographic {
            let half_height = self.half_height_at_target();
            let half_width = half_height * aspect;
            let half_depth = self.ortho_half_depth();
            // Swapped near/far gives the reversed-Z mapping: z = +half_depth → 1, −half_depth → 0.
            directx::orthographic(
                -half_width,
                half_width,
                -half_height,
                half_height,
                half_depth,
                -half_depth,
            )
        } else {
            directx::perspective_infinite_reverse(self.fov_y, aspect, self.near())
        }
    }

    /// The product `clip_from_view · view_from_world`.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// Screen position of a world point, `None` when it is behind a perspective camera.
    pub fn world_to_screen(&self, point: Vec3, viewport: ViewportRect) -> Option<Vec2> {
        let clip = self.clip_from_world(viewport.aspect()) * point.extend(1.0);
        if !self.orthographic && clip.w <= MIN_CLIP_W {
            return None;
        }
        Some(viewport.screen_from_ndc(clip.xy() / clip.w))
    }

    /// The picking ray through a screen point: (origin, unit direction).
    ///
    /// Perspective rays start at the eye; orthographic rays start on the near face of the view
    /// volume (behind the eye), so everything visible lies at a positive ray parameter.
    pub fn ray(&self, screen: Vec2, viewport: ViewportRect) -> (Vec3, Vec3) {
        let ndc = viewport.ndc_from_screen(screen);
        let half_height = (0.5 * self.fov_y).tan();
        let half_width = half_height * viewport.aspect();
        let (right, up, forward) = (self.right(), self.up(), self.forward());
        if self.orthographic {
            let offset = self.distance * (right * ndc.x * half_width + up * ndc.y * half_height);
            let origin = self.eye() + offset - forward * self.ortho_half_depth();
            (origin, forward)
        } else {
            let direction = forward + right * ndc.x * half_width + up * ndc.y * half_height;
            (self.eye(), direction.normalize())
        }
    }

    /// The point of the plane through the target (facing the camera) that is under `screen`;
    /// the same formula holds for both projections since the visible half height at the target
    /// depth is `distance · tan(fov_y / 2)` in each.
    pub fn point_on_target_plane(&self, screen: Vec2, viewport: ViewportRect) -> Vec3 {
        let ndc = viewport.ndc_from_screen(screen);
        let half_height = self.half_height_at_target();
        self.target
            + self.right() * (ndc.x * half_height * viewport.aspect())
            + self.up() * (ndc.y * half_height)
    }

    /// World meters covered by one screen pixel at the depth of `point` (for constant-size gizmos).
    pub fn world_per_pixel(&self, point: Vec3, viewport_height_px: f32) -> f32 {
        let depth = if self.orthographic {
            self.distance
        } else {
            (point - self.eye()).dot(self.forward()).max(self.near())
        };
        2.0 * depth * (0.5 * self.fov_y).tan() / viewport_height_px.max(1.0)
    }

    /// Turntable orbit by a mouse drag in pixels (right drag turns the scene right, down drag
    /// tilts its top toward the viewer).
    pub fn orbit(&mut self, dx_pixels: f32, dy_pixels: f32) {
        use std::f32::consts::{FRAC_PI_2, TAU};
        self.yaw = (self.yaw - dx_pixels * ORBIT_RADIANS_PER_PIXEL).rem_euclid(TAU);
        self.pitch =
            (self.pitch + dy_pixels * ORBIT_RADIANS_PER_PIXEL).clamp(-FRAC_PI_2, FRAC_PI_2);
    }

    /// Pan so the point at the target's depth follows the cursor by `delta_pixels`.
    pub fn pan(&mut self, delta_pixels: Vec2, viewport_size: Vec2) {
        let meters_per_pixel = 2.0 * self.half_height_at_target() / viewport_size.y.max(1.0);
        self.target +=
            meters_per_pixel * (self.up() * delta_pixels.y - self.right() * delta_pixels.x);
    }

    /// Zoom by `wheel` notches (positive zooms in) toward the point under `cursor`.
    ///
    /// The whole camera is scaled about the point under the cursor on the target's depth plane,
    /// so every world point on the cursor's ray stays under the cursor, in both projections.
    /// `cursor` is relative to the viewport's top-left corner.
    pub fn zoom_to(&mut self, wheel: f32, cursor: Vec2, viewport_size: Vec2) {
        if !wheel.is_finite() {
            return;
        }
        let new_distance =
            (self.distance * ZOOM_FACTOR_PER_NOTCH.powf(-wheel)).clamp(MIN_DISTANCE, MAX_DISTANCE);
        let scale = new_distance / self.distance;
        let fixed_point =
            self.point_on_target_plane(cursor, ViewportRect::from_size(viewport_size));
        self.target = fixed_point + (self.target - fixed_point) * scale;
        self.distance = new_distance;
    }

    /// Center on a bounding sphere and set the distance so it fits the viewport with a margin.
    pub fn frame(&mut self, center: Vec3, radius: f32, aspect: f32) {
        let radius = if radius.is_finite() && radius > 0.0 {
            radius
        } else {
            1.0
        };
        let aspect = sanitize_aspect(aspect);
        let tan_half_y = (0.5 * self.fov_y).tan();
        let tan_half_x = tan_half_y * aspect;
        let tan_half_min = tan_half_y.min(tan_half_x);
        let distance = if self.orthographic {
            radius / tan_half_min
        } else {
            // The sphere touches the narrower frustum side: sin(half angle) = r / d.
            radius / tan_half_min.atan().sin()
        };
        if center.is_finite() {
            self.target = center;
        }
        self.distance = (distance * FRAME_MARGIN).clamp(MIN_DISTANCE, MAX_DISTANCE);
    }

    /// Jump to one of the six axis-aligned views, keeping target and distance.
    pub fn set_view(&mut self, view: StandardView) {
        (self.yaw, self.pitch) = view.yaw_pitch();
    }
}

/// Width over height of a size, 1 when degenerate.
fn aspect_of(size: Vec2) -> f32 {
    sanitize_aspect(size.x / size.y)
}

/// A finite positive aspect ratio (1 for anything else).
fn sanitize_aspect(aspect: f32) -> f32 {
    if aspect.is_finite() && aspect > 0.0 {
        aspect
    } else {
        1.0
    }
}
