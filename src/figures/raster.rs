//! SVG to PNG in-process (resvg), with the system's fonts for the text.

use resvg::{tiny_skia, usvg};
use std::sync::Arc;

/// A font database loaded once and shared by every rasterisation.
pub struct Rasteriser {
    fonts: Arc<usvg::fontdb::Database>,
}

impl Default for Rasteriser {
    fn default() -> Self {
        Self::new()
    }
}

impl Rasteriser {
    /// Load the system fonts and map the SVG's `sans-serif` to one that exists (DejaVu
    /// Sans when installed: fontdb's default, Arial, is rarely present on Linux).
    pub fn new() -> Self {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        let families: Vec<String> = db
            .faces()
            .flat_map(|f| f.families.iter().map(|(name, _)| name.clone()))
            .collect();
        let pick = ["DejaVu Sans", "Liberation Sans", "Arial", "Helvetica"]
            .into_iter()
            .find(|want| families.iter().any(|f| f == want))
            .map(str::to_string)
            .or_else(|| families.first().cloned());
        if let Some(family) = pick {
            db.set_sans_serif_family(family);
        }
        Self {
            fonts: Arc::new(db),
        }
    }

    /// Are there fonts to draw the text with?
    pub fn has_fonts(&self) -> bool {
        self.fonts.len() > 0
    }

    /// Rasterise `svg` to a PNG `width` pixels wide (the height keeps the aspect ratio).
    pub fn png(&self, svg: &str, width: u32) -> Result<Vec<u8>, String> {
        let options = usvg::Options {
            fontdb: self.fonts.clone(),
            ..Default::default()
        };
        let tree = usvg::Tree::from_str(svg, &options).map_err(|e| format!("SVG: {e}"))?;
        let size = tree.size();
        let scale = width as f32 / size.width();
        let height = (size.height() * scale).ceil().max(1.0) as u32;
        let mut pixmap = tiny_skia::Pixmap::new(width.max(1), height)
            .ok_or_else(|| format!("cannot allocate a {width} x {height} image"))?;
        pixmap.fill(tiny_skia::Color::WHITE);
        resvg::render(
            &tree,
            tiny_skia::Transform::from_scale(scale, scale),
            &mut pixmap.as_mut(),
        );
        pixmap.encode_png().map_err(|e| format!("PNG: {e}"))
    }
}
