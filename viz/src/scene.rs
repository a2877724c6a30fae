//! A tiny retained scene (pixel coordinates, y down) shared by the SVG and raster back ends.

/// An opaque RGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) struct Color(pub u8, pub u8, pub u8);

impl Color {
    pub const WHITE: Color = Color(255, 255, 255);
    pub const BLACK: Color = Color(0, 0, 0);
    pub const AXIS: Color = Color(60, 60, 60);
    pub const GRID: Color = Color(225, 225, 225);
    pub const REF: Color = Color(170, 40, 40);

    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// Colours of the series, in order (cycled).
pub(crate) const SERIES: [Color; 6] = [
    Color(31, 90, 180),
    Color(230, 120, 20),
    Color(40, 150, 60),
    Color(150, 60, 170),
    Color(120, 80, 40),
    Color(20, 160, 170),
];

/// Horizontal text anchoring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Anchor {
    Start,
    Middle,
    End,
}

/// One drawing primitive.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Shape {
    /// An open polyline (one point: a dot of diameter `width`).
    Line {
        pts: Vec<(f32, f32)>,
        color: Color,
        width: f32,
        dashed: bool,
    },
    /// An axis-aligned rectangle.
    Rect {
        x: f32,
        y: f32,
        w: f32,
        h: f32,
        fill: Option<Color>,
        stroke: Option<Color>,
    },
    /// A filled disc.
    Circle {
        cx: f32,
        cy: f32,
        r: f32,
        fill: Color,
    },
    /// Text whose baseline passes through `(x, y)`; `rotated` turns it 90° counter-clockwise
    /// about that point (reading bottom to top).
    Text {
        x: f32,
        y: f32,
        size: f32,
        anchor: Anchor,
        rotated: bool,
        color: Color,
        text: String,
    },
}

/// A picture: size, background and primitives painted in order.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Scene {
    pub width: u32,
    pub height: u32,
    pub background: Color,
    pub shapes: Vec<Shape>,
}

impl Scene {
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            background: Color::WHITE,
            shapes: Vec::new(),
        }
    }

    pub fn line(&mut self, pts: Vec<(f32, f32)>, color: Color, width: f32, dashed: bool) {
        self.shapes.push(Shape::Line {
            pts,
            color,
            width,
            dashed,
        });
    }

    pub fn text(&mut self, x: f32, y: f32, size: f32, anchor: Anchor, text: &str, color: Color) {
        if !text.is_empty() {
            let text = text.to_string();
            self.shapes.push(Shape::Text {
                x,
                y,
                size,
                anchor,
                rotated: false,
                color,
                text,
            });
        }
    }
}
