//! Atomic writes through tempfile: the bytes go to a temporary file in the
//! target's folder, are flushed to disk and the file is renamed over the
//! target, so a reader sees the old file or the whole new one, never a part.
//! Files are created `0644` (tempfile's own default is `0600`): output folders
//! are shared.

use crate::OutputError;
use std::io::Write;
use std::path::Path;
use viz::{Figure, Heatmap, VizError};

/// Something drawn that renders to SVG and PNG (a figure of plots, a heatmap).
pub trait Drawing {
    /// Pixel size of the PNG.
    fn default_size(&self) -> (u32, u32);
    /// The SVG document.
    fn to_svg(&self) -> String;
    /// The PNG bytes at `width` × `height`.
    fn to_png(&self, width: u32, height: u32) -> Result<Vec<u8>, VizError>;
}

impl Drawing for Figure {
    fn default_size(&self) -> (u32, u32) {
        Figure::default_size(self)
    }
    fn to_svg(&self) -> String {
        Figure::to_svg(self)
    }
    fn to_png(&self, width: u32, height: u32) -> Result<Vec<u8>, VizError> {
        Figure::to_png(self, width, height)
    }
}

impl Drawing for Heatmap {
    fn default_size(&self) -> (u32, u32) {
        Heatmap::default_size(self)
    }
    fn to_svg(&self) -> String {
        Heatmap::to_svg(self)
    }
    fn to_png(&self, width: u32, height: u32) -> Result<Vec<u8>, VizError> {
        Heatmap::to_png(self, width, height)
    }
}

/// Write `bytes` to `path` atomically (the folder must exist).
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let io = |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    use std::os::unix::fs::PermissionsExt;
    let mut tmp = tempfile::Builder::new()
        .prefix(".flatwalk-")
        .suffix(".tmp")
        .permissions(std::fs::Permissions::from_mode(0o644))
        .tempfile_in(dir)
        .map_err(io)?;
    tmp.write_all(bytes).map_err(io)?;
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

/// Write `dir/stem.svg` and `dir/stem.png` (the figure's default size),
/// each atomically; returns the two file names.
pub fn write_figure(
    dir: &Path,
    stem: &str,
    fig: &impl Drawing,
) -> Result<[String; 2], OutputError> {
    if stem.is_empty() || stem.contains(['/', '\\']) {
        return Err(OutputError::Encode {
            what: format!("figure `{stem}`"),
            reason: "bad file stem".into(),
        });
    }
    let (w, h) = fig.default_size();
    let png = fig.to_png(w, h)?;
    let (svg_name, png_name) = (format!("{stem}.svg"), format!("{stem}.png"));
    write(&dir.join(&svg_name), fig.to_svg().as_bytes())?;
    write(&dir.join(&png_name), &png)?;
    Ok([svg_name, png_name])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_whole_files_and_leaves_no_temporaries() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write(&p, b"first").unwrap();
        write(&p, b"second, longer").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"second, longer");
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert_eq!(names, ["a.txt"]);
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o644, "{mode:o}");
    }

    #[test]
    fn a_missing_folder_is_an_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("no/such/x.csv");
        let e = write(&p, b"x").unwrap_err().to_string();
        assert!(e.contains("x.csv"), "{e}");
        assert!(!p.exists());
    }
}
