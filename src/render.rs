//! SVG figures: a scene (polygons, cover discs, the object at each probe, labels) and, on top of
//! the same frame, anything drawn in workspace coordinates (slices, witness paths).

use crate::geometry::{Bounds, Disc, Polygon, Pose, P2};
use crate::scene::Scene;
use std::fmt::Write;

/// Colours for regions / components, cycled.
pub const PALETTE: [&str; 10] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
    "#bcbd22", "#7f7f7f",
];

/// An SVG canvas in workspace coordinates (y up), scaled to a fixed pixel width.
pub struct Svg {
    view: Bounds,
    scale: f64,
    body: String,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Svg {
    /// A canvas showing `view`, `width_px` pixels wide.
    pub fn new(view: Bounds, width_px: f64) -> Self {
        let scale = width_px / view.width().max(1e-300);
        Svg {
            view,
            scale,
            body: String::new(),
        }
    }

    fn px(&self, p: &P2) -> (f64, f64) {
        (
            (p.x - self.view.xmin) * self.scale,
            (self.view.ymax - p.y) * self.scale,
        )
    }

    /// Line width of `w` pixels whatever the scale.
    fn stroke(w: f64) -> String {
        format!("{w:.2}")
    }

    pub fn polygon(&mut self, poly: &Polygon, fill: &str, stroke: &str, opacity: f64) {
        self.points_polygon(poly.vertices(), fill, stroke, opacity);
    }

    pub fn points_polygon(&mut self, pts: &[P2], fill: &str, stroke: &str, opacity: f64) {
        let pts: Vec<String> = pts
            .iter()
            .map(|v| {
                let (x, y) = self.px(v);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let _ = writeln!(
            self.body,
            r#"<polygon points="{}" fill="{fill}" fill-opacity="{opacity}" stroke="{stroke}" stroke-width="{}"/>"#,
            pts.join(" "),
            Self::stroke(0.8)
        );
    }

    pub fn circle(&mut self, d: &Disc, fill: &str, stroke: &str, opacity: f64) {
        let (x, y) = self.px(&d.center());
        let _ = writeln!(
            self.body,
            r#"<circle cx="{x:.2}" cy="{y:.2}" r="{:.2}" fill="{fill}" fill-opacity="{opacity}" stroke="{stroke}" stroke-width="{}"/>"#,
            d.r * self.scale,
            Self::stroke(0.4)
        );
    }

    pub fn polyline(&mut self, pts: &[P2], stroke: &str, width_px: f64) {
        let pts: Vec<String> = pts
            .iter()
            .map(|v| {
                let (x, y) = self.px(v);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{stroke}" stroke-width="{width_px:.2}"/>"#,
            pts.join(" ")
        );
    }

    pub fn text(&mut self, at: &P2, text: &str, colour: &str, size_px: f64) {
        let (x, y) = self.px(at);
        let _ = writeln!(
            self.body,
            r#"<text x="{x:.2}" y="{y:.2}" font-family="sans-serif" font-size="{size_px:.1}" fill="{colour}">{}</text>"#,
            esc(text)
        );
    }

    /// A caption in pixel coordinates from the top-left corner.
    pub fn caption(&mut self, text: &str) {
        let _ = writeln!(
            self.body,
            r#"<text x="8" y="18" font-family="sans-serif" font-size="14" fill="black">{}</text>"#,
            esc(text)
        );
    }

    pub fn finish(self) -> String {
        let w = self.view.width() * self.scale;
        let h = self.view.height() * self.scale;
        format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.2} {h:.2}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{}</svg>\n",
            self.body
        )
    }
}

/// The view of a scene figure: its bounds and obstacles, with a margin.
pub fn scene_view(scene: &Scene) -> Bounds {
    let mut b = scene.bounds;
    let ob = scene.obstacles.bounds();
    if !ob.is_empty() {
        b.include_point(&P2::new(ob.xmin, ob.ymin));
        b.include_point(&P2::new(ob.xmax, ob.ymax));
    }
    b.grown(0.03 * b.width().max(b.height()))
}

fn region_colour(scene: &Scene, region: Option<&str>) -> &'static str {
    match region {
        None => "#444444",
        Some(r) => {
            let i = scene
                .truth
                .regions
                .iter()
                .position(|x| x.name == r)
                .unwrap_or(0);
            PALETTE[i % PALETTE.len()]
        }
    }
}

/// Draws the object at a pose: its polygon outline and its discs.
pub fn draw_object(svg: &mut Svg, scene: &Scene, pose: &Pose, colour: &str) {
    if let Some(p) = &scene.object.polygon {
        svg.polygon(&p.transformed(pose), colour, colour, 0.15);
    }
    for d in scene.object.discs_at(pose) {
        svg.circle(&d, colour, colour, 0.35);
    }
}

/// Draws the obstacles: polygons in grey, their cover discs in blue outline, explicit discs grey.
pub fn draw_obstacles(svg: &mut Svg, scene: &Scene) {
    for p in &scene.obstacles.polygons {
        svg.polygon(p, "#9a9a9a", "#555555", 0.6);
    }
    let explicit = scene.obstacles.explicit_discs.len();
    for (k, d) in scene.obstacles.discs.iter().enumerate() {
        if k < explicit {
            svg.circle(d, "#7a7a7a", "#444444", 0.7);
        } else {
            svg.circle(d, "#4a78c8", "#2a4a88", 0.25);
        }
    }
}

/// The scene figure: polygons, cover discs, the object at each probe, labels.
pub fn render_scene(scene: &Scene) -> String {
    let view = scene_view(scene);
    let mut svg = Svg::new(view, 1000.0);
    draw_obstacles(&mut svg, scene);
    let label_size = 12.0;
    for p in &scene.probes {
        let colour = region_colour(scene, p.region.as_deref());
        draw_object(&mut svg, scene, &p.pose, colour);
        let label = match &p.region {
            Some(r) => format!("{} [{r}]", p.name),
            None => p.name.clone(),
        };
        svg.text(
            &P2::new(p.pose.x, p.pose.y + scene.object.diam() * 1.1),
            &label,
            colour,
            label_size,
        );
    }
    svg.caption(&format!(
        "{}: {} obstacle discs (R = {}), {} object discs, {} probes",
        scene.name,
        scene.obstacles.discs.len(),
        scene.cover.obstacle_radius,
        scene.object.discs.len(),
        scene.probes.len()
    ));
    svg.finish()
}

/// One slice of the slice method: its collision discs, its free triangles coloured by graph
/// component (the infinity component pale grey, outside the hull left white), probes marked
/// (filled when their orientation lies in this slice).
pub fn render_slice(scene: &Scene, view: &crate::slice::SliceView) -> String {
    let (mut svg, components) = slice_svg(scene, view);
    svg.caption(&format!(
        "{}: slice {} (theta in [{:.4}, {:.4}], core at {:.4}, shrink {:.4}); {} discs, {} free triangles, {} bounded components",
        scene.name,
        view.slice,
        view.lo,
        view.hi,
        view.phi,
        view.shrink,
        view.discs.len(),
        view.free_triangles.len(),
        components
    ));
    svg.finish()
}

/// The slice figure without its caption, and the number of bounded components drawn.
fn slice_svg(scene: &Scene, view: &crate::slice::SliceView) -> (Svg, usize) {
    let mut b = scene_view(scene);
    for d in &view.discs {
        b.include_disc(d);
    }
    let mut svg = Svg::new(b, 1000.0);
    for d in &view.discs {
        svg.circle(d, "#f4b6b6", "#c06060", 0.5);
    }
    // Stable colours: components in order of first appearance.
    let mut order: Vec<usize> = Vec::new();
    for t in &view.free_triangles {
        if t.component != view.infinity && !order.contains(&t.component) {
            order.push(t.component);
        }
    }
    for t in &view.free_triangles {
        let pts: Vec<P2> = t.p.iter().map(|q| P2::new(q[0], q[1])).collect();
        let colour = if t.component == view.infinity {
            "#dddddd"
        } else {
            let i = order.iter().position(|&c| c == t.component).unwrap_or(0);
            PALETTE[i % PALETTE.len()]
        };
        svg.points_polygon(&pts, colour, "none", 0.55);
    }
    let hull: Vec<P2> = view.hull.iter().map(|q| P2::new(q[0], q[1])).collect();
    if hull.len() >= 2 {
        let mut closed = hull.clone();
        closed.push(hull[0]);
        svg.polyline(&closed, "#888888", 0.8);
    }
    let mark = scene.object.min_radius().max(1e-9) * 0.6;
    for p in &scene.probes {
        let theta = crate::geometry::wrap_angle(p.pose.theta);
        let inside = theta >= view.lo && theta <= view.hi
            || crate::geometry::wrap_angle(theta - view.lo) <= view.hi - view.lo;
        let d = Disc::new(p.pose.x, p.pose.y, mark);
        svg.circle(&d, if inside { "black" } else { "white" }, "black", 1.0);
        svg.text(
            &P2::new(p.pose.x + mark * 1.5, p.pose.y + mark * 1.5),
            &p.name,
            "black",
            11.0,
        );
    }
    (svg, order.len())
}

/// The bottleneck of a narrow passage (issue 15): on the slice containing its orientation
/// when the slice method's view is given (else on the scene's obstacles), the object posed
/// at the bottleneck, a cross at its reference point and the object's discs grown by the
/// width (`grown`, the clearance the passage allows) drawn as outlines.
pub fn render_bottleneck(
    scene: &Scene,
    view: Option<&crate::slice::SliceView>,
    pose: &Pose,
    grown: Option<f64>,
    caption: &str,
) -> String {
    let mut svg = match view {
        Some(v) => slice_svg(scene, v).0,
        None => {
            let mut svg = Svg::new(scene_view(scene), 1000.0);
            draw_obstacles(&mut svg, scene);
            svg
        }
    };
    draw_object(&mut svg, scene, pose, PALETTE[2]);
    if let Some(g) = grown.filter(|g| g.is_finite() && *g > 0.0) {
        for d in scene.object.discs_at(pose) {
            svg.circle(&Disc::new(d.x, d.y, d.r + g), "none", PALETTE[4], 1.0);
        }
    }
    let s = scene.object.min_radius().max(1e-9);
    svg.polyline(
        &[
            P2::new(pose.x - s, pose.y - s),
            P2::new(pose.x + s, pose.y + s),
        ],
        "black",
        1.5,
    );
    svg.polyline(
        &[
            P2::new(pose.x - s, pose.y + s),
            P2::new(pose.x + s, pose.y - s),
        ],
        "black",
        1.5,
    );
    svg.caption(caption);
    svg.finish()
}

/// The scene figure with a path: the reference point's trajectory and the object drawn at
/// evenly spread poses along it.
pub fn render_path(scene: &Scene, path: &[Pose], title: &str) -> String {
    let mut view = scene_view(scene);
    for p in path {
        view.include_point(&P2::new(p.x, p.y));
    }
    let mut svg = Svg::new(view.grown(0.02 * view.width()), 1000.0);
    draw_obstacles(&mut svg, scene);
    let shown = 12usize.min(path.len());
    for k in 0..shown {
        let i = if shown <= 1 {
            0
        } else {
            k * (path.len() - 1) / (shown - 1)
        };
        draw_object(&mut svg, scene, &path[i], PALETTE[2]);
    }
    let pts: Vec<P2> = path.iter().map(|p| P2::new(p.x, p.y)).collect();
    svg.polyline(&pts, "#d62728", 1.5);
    svg.caption(title);
    svg.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bottleneck_figure_shows_the_pose_on_the_slice_or_the_scene() {
        let scene = crate::families::build_family("corridor:kappa=1").unwrap();
        let pose = Pose::new(17.0, 6.0, 0.0);
        let plain = render_bottleneck(&scene, None, &pose, Some(0.5), "narrowest passage");
        assert!(plain.starts_with("<?xml") && plain.contains("narrowest passage"));
        // The object's discs grown by the width are outlined (fill none) around the pose.
        assert_eq!(plain.matches(r#"fill="none" fill-opacity="1""#).count(), 5);
        let given = [("eps_frac".to_string(), "0.3".to_string())].into();
        let sol = crate::slice::build_slice_solution(&scene, &given, 1).unwrap();
        let view = sol.slice_view(0.0);
        let on_slice = render_bottleneck(&scene, Some(&view), &pose, None, "slice figure");
        assert!(on_slice.contains("slice figure"));
        assert_eq!(
            on_slice.matches(r#"fill="none" fill-opacity="1""#).count(),
            0
        );
        // The slice's free triangles are drawn (polygons beyond the object's own).
        assert!(on_slice.matches("<polygon").count() > plain.matches("<polygon").count());
    }
}
