//! Text in the built-in bitmap font ([`super::glyphs`]), horizontal or turned a quarter turn
//! anticlockwise (read bottom to top, for a y-axis title), at an integer scale.

use super::canvas::{Canvas, Rgb};
use super::glyphs::{glyph, GLYPH_HEIGHT, GLYPH_WIDTH};

/// Where the anchor point sits along the text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    Start,
    Centre,
    End,
}

/// One glyph and the gap after it, in unscaled pixels.
const ADVANCE: i64 = GLYPH_WIDTH as i64 + 1;

/// The height of a capital (rows above the baseline) at `scale`.
pub fn cap_height(scale: i64) -> i64 {
    7 * scale
}

/// The length of `text` along its direction at `scale`, the last glyph's gap left out.
pub fn text_width(text: &str, scale: i64) -> i64 {
    let n = text.chars().count() as i64;
    if n == 0 {
        0
    } else {
        (n * ADVANCE - 1) * scale
    }
}

fn start(anchor: i64, len: i64, align: Align) -> i64 {
    match align {
        Align::Start => anchor,
        Align::Centre => anchor - len / 2,
        Align::End => anchor - len,
    }
}

/// Draws `text` left to right; `top` is the top of the capitals, `x` the anchor along the line.
pub fn draw_text(canvas: &mut Canvas, x: i64, top: i64, text: &str, scale: i64, colour: Rgb, align: Align) {
    let x0 = start(x, text_width(text, scale), align);
    for (k, c) in text.chars().enumerate() {
        let gx0 = x0 + k as i64 * ADVANCE * scale;
        for (gy, row) in glyph(c).iter().enumerate() {
            for gx in 0..GLYPH_WIDTH {
                if row >> (GLYPH_WIDTH - 1 - gx) & 1 == 1 {
                    canvas.fill_rect(gx0 + i64::from(gx) * scale, top + gy as i64 * scale, scale, scale, colour);
                }
            }
        }
    }
}

/// Draws `text` bottom to top; `left` is where the tops of the capitals face, `y` the anchor
/// along the text (its first character is at the bottom).
pub fn draw_text_up(canvas: &mut Canvas, left: i64, y: i64, text: &str, scale: i64, colour: Rgb, align: Align) {
    let len = text_width(text, scale);
    // Along the text, "start" is the bottom: the anchor measured upwards from there.
    let bottom = match align {
        Align::Start => y,
        Align::Centre => y + len / 2,
        Align::End => y + len,
    };
    for (k, c) in text.chars().enumerate() {
        let along0 = k as i64 * ADVANCE * scale;
        for (gy, row) in glyph(c).iter().enumerate().take(GLYPH_HEIGHT as usize) {
            for gx in 0..GLYPH_WIDTH {
                if row >> (GLYPH_WIDTH - 1 - gx) & 1 == 1 {
                    let along = along0 + i64::from(gx) * scale;
                    canvas.fill_rect(left + gy as i64 * scale, bottom - along - scale + 1, scale, scale, colour);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plots::canvas::{BLACK, WHITE};

    fn ink(c: &Canvas) -> Vec<(u32, u32)> {
        let mut v = Vec::new();
        for y in 0..c.height() {
            for x in 0..c.width() {
                if c.pixel(x, y) == Some(BLACK) {
                    v.push((x, y));
                }
            }
        }
        v
    }

    #[test]
    fn widths_and_alignment() {
        assert_eq!(text_width("", 1), 0);
        assert_eq!(text_width("ab", 1), 11);
        assert_eq!(text_width("ab", 2), 22);
        // "-" is one row of five pixels at row 3.
        let mut c = Canvas::new(20, 10, WHITE);
        draw_text(&mut c, 10, 0, "-", 1, BLACK, Align::End);
        assert_eq!(ink(&c), (5..10).map(|x| (x, 3)).collect::<Vec<_>>());
        let mut c = Canvas::new(20, 10, WHITE);
        draw_text(&mut c, 10, 0, "-", 1, BLACK, Align::Centre);
        assert_eq!(ink(&c), (8..13).map(|x| (x, 3)).collect::<Vec<_>>());
    }

    #[test]
    fn upright_text_turns_anticlockwise() {
        // The "-" bar (row 3, columns 0–4) becomes column 3, rising from the anchor.
        let mut c = Canvas::new(10, 20, WHITE);
        draw_text_up(&mut c, 0, 15, "-", 1, BLACK, Align::Start);
        assert_eq!(ink(&c), (11..16).map(|y| (3, y)).collect::<Vec<_>>());
        // The dot of "i" (top row) is on the left.
        let mut c = Canvas::new(10, 20, WHITE);
        draw_text_up(&mut c, 0, 15, "i", 1, BLACK, Align::Start);
        assert_eq!(c.pixel(0, 13), Some(BLACK));
    }
}
