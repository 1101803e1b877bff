//! An 8-bit RGB pixel buffer with the few drawing operations the plots need, and its PNG
//! encoding.
//!
//! Drawing is integer and unantialiased on purpose: the same data always gives the same
//! pixels (and so the same PNG bytes), and tests can check exact colours. Everything drawn
//! outside the buffer is clipped, never an error.

use crate::EvalError;
use std::path::Path;

/// An RGB colour.
pub type Rgb = [u8; 3];

pub const WHITE: Rgb = [255, 255, 255];
pub const BLACK: Rgb = [0, 0, 0];

/// A `width` × `height` RGB image, rows top to bottom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Canvas {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

impl Canvas {
    /// A canvas filled with `background`.
    pub fn new(width: u32, height: u32, background: Rgb) -> Self {
        let n = width as usize * height as usize;
        Self { width, height, rgb: background.repeat(n) }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The pixels, row by row, three bytes (R, G, B) each.
    pub fn rgb(&self) -> &[u8] {
        &self.rgb
    }

    /// The colour at `(x, y)`, `None` outside the canvas.
    pub fn pixel(&self, x: u32, y: u32) -> Option<Rgb> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = 3 * (y as usize * self.width as usize + x as usize);
        Some([self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]])
    }

    /// Sets one pixel (clipped).
    pub fn set(&mut self, x: i64, y: i64, c: Rgb) {
        if x < 0 || y < 0 || x >= i64::from(self.width) || y >= i64::from(self.height) {
            return;
        }
        let i = 3 * (y as usize * self.width as usize + x as usize);
        self.rgb[i..i + 3].copy_from_slice(&c);
    }

    /// Fills the rectangle with top-left `(x, y)` and size `w` × `h` (clipped).
    pub fn fill_rect(&mut self, x: i64, y: i64, w: i64, h: i64, c: Rgb) {
        let x0 = x.max(0);
        let y0 = y.max(0);
        let x1 = (x + w).min(i64::from(self.width));
        let y1 = (y + h).min(i64::from(self.height));
        for yy in y0..y1 {
            for xx in x0..x1 {
                self.set(xx, yy, c);
            }
        }
    }

    /// A one-pixel outline of the rectangle with top-left `(x, y)` and size `w` × `h`.
    pub fn outline_rect(&mut self, x: i64, y: i64, w: i64, h: i64, c: Rgb) {
        self.fill_rect(x, y, w, 1, c);
        self.fill_rect(x, y + h - 1, w, 1, c);
        self.fill_rect(x, y, 1, h, c);
        self.fill_rect(x + w - 1, y, 1, h, c);
    }

    /// A straight line between two pixel centres, `thickness` pixels wide (a square pen
    /// stepped along Bresenham's line).
    pub fn line(&mut self, from: (i64, i64), to: (i64, i64), thickness: i64, c: Rgb) {
        let (mut x, mut y) = from;
        let dx = (to.0 - x).abs();
        let dy = -(to.1 - y).abs();
        let sx = if x < to.0 { 1 } else { -1 };
        let sy = if y < to.1 { 1 } else { -1 };
        let mut err = dx + dy;
        let half = (thickness - 1) / 2;
        loop {
            self.fill_rect(x - half, y - half, thickness.max(1), thickness.max(1), c);
            if (x, y) == to {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
    }

    /// A filled disc (`ring` = 0) or a ring `ring` pixels thick, centred on `(cx, cy)`.
    pub fn disc(&mut self, cx: i64, cy: i64, radius: i64, ring: i64, c: Rgb) {
        let outer = radius * radius + radius;
        let inner_r = radius - ring;
        let inner = if ring > 0 && inner_r >= 0 { inner_r * inner_r + inner_r } else { -1 };
        for dy in -radius..=radius {
            for dx in -radius..=radius {
                let d = dx * dx + dy * dy;
                if d <= outer && d > inner {
                    self.set(cx + dx, cy + dy, c);
                }
            }
        }
    }

    /// The image as PNG bytes (8-bit RGB, fixed compression settings, no metadata, so the
    /// same pixels always give the same bytes).
    pub fn encode_png(&self, plot: &str) -> Result<Vec<u8>, EvalError> {
        let err = |source| EvalError::PlotEncode { plot: plot.to_string(), source };
        let mut bytes = Vec::new();
        let mut encoder = png::Encoder::new(&mut bytes, self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Balanced);
        let mut writer = encoder.write_header().map_err(err)?;
        writer.write_image_data(&self.rgb).map_err(err)?;
        writer.finish().map_err(err)?;
        Ok(bytes)
    }

    /// Encodes the image and writes it to `path`.
    pub fn write_png(&self, path: &Path) -> Result<(), EvalError> {
        let bytes = self.encode_png(&path.display().to_string())?;
        affgrasp_geometry::io::write_atomically(path, &bytes).map_err(|source| EvalError::PlotWrite { path: path.to_path_buf(), source })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drawing_is_clipped() {
        let mut c = Canvas::new(4, 3, WHITE);
        c.fill_rect(-2, -2, 4, 4, BLACK);
        c.line((-5, 2), (10, 2), 1, [1, 2, 3]);
        assert_eq!(c.pixel(1, 1), Some(BLACK));
        assert_eq!(c.pixel(2, 0), Some(WHITE));
        assert_eq!(c.pixel(3, 2), Some([1, 2, 3]));
        assert_eq!(c.pixel(4, 0), None);
    }

    #[test]
    fn diagonal_line_hits_every_step() {
        let mut c = Canvas::new(10, 10, WHITE);
        c.line((0, 9), (9, 0), 1, BLACK);
        for i in 0..10 {
            assert_eq!(c.pixel(i, 9 - i), Some(BLACK));
        }
        assert_eq!(c.pixel(0, 0), Some(WHITE));
    }

    #[test]
    fn ring_leaves_centre_empty() {
        let mut c = Canvas::new(11, 11, WHITE);
        c.disc(5, 5, 4, 1, BLACK);
        assert_eq!(c.pixel(5, 5), Some(WHITE));
        assert_eq!(c.pixel(9, 5), Some(BLACK));
        c.disc(5, 5, 2, 0, BLACK);
        assert_eq!(c.pixel(5, 5), Some(BLACK));
    }
}
