//! An MTL material's texture statements, each file read once whatever number of materials name it: `map_Kd`
//! (the colour map) and `map_d` (its mask), joined into the one texture a part samples; `map_Ka` (the ambient
//! map, where it is not the colour map, which scales the ambient term already), `map_Ke` (the emission map) and
//! `norm` or a `map_Bump` holding a normal map (a grey `map_Bump` is a height map, not drawn, with a warning).
//! A colour map with an alpha channel, or any mask, makes the part a cut-out (alpha-tested at 0.5, `d` scaling
//! the coverage, double-sided); `d` below 1 without either is translucency, which is drawn opaque with a warning.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::SceneError;
use super::texture::{TermMaps, Texels, Texture, TextureError};
use crate::model::shading::Material;

/// The alpha test of MTL cut-outs: MTL gives none; 0.5 is what viewers and glTF's default use.
pub const MTL_ALPHA_CUTOFF: f32 = 0.5;

/// Where an MTL statement is, for messages: the file (the MTL's, or the OBJ's when no MTL was read) and the
/// line of each keyword of the material.
pub struct Statements<'a> {
    /// The file the material's statements are in.
    pub file: &'a Path,
    /// The folder texture names are relative to.
    pub dir: &'a Path,
    /// The line of each keyword of the material, where known.
    pub lines: Option<&'a HashMap<String, usize>>,
    /// The material's name.
    pub material: &'a str,
}

impl Statements<'_> {
    /// `file:line: material "name": what`.
    fn at(&self, keyword: &str, what: &str) -> String {
        let line = self.lines.and_then(|l| l.get(keyword)).map(|l| format!(":{l}")).unwrap_or_default();
        format!("{}{line}: material {:?}: {what}", self.file.display(), self.material)
    }
}

/// The textures of one OBJ's materials, each file read once.
#[derive(Default)]
pub struct MtlMaps {
    files: HashMap<(PathBuf, Texels), Option<Arc<Texture>>>,
    joined: HashMap<(Option<PathBuf>, PathBuf), Arc<Texture>>,
}

impl MtlMaps {
    /// The texture and term maps of material `mtl`, and its material with the alpha test set where it cuts out;
    /// a map that cannot be read is a warning (the part goes without it), one too large an error.
    pub fn resolve(
        &mut self,
        mtl: &tobj::Material,
        mut material: Material,
        at: &Statements<'_>,
        warnings: &mut Vec<String>,
    ) -> Result<(Material, Option<Arc<Texture>>, TermMaps), SceneError> {
        let colour = self.map(mtl.diffuse_texture.as_deref(), "map_Kd", Texels::Colour, at, warnings)?;
        let ambient = self.map(mtl.ambient_texture.as_deref(), "map_Ka", Texels::Colour, at, warnings)?;
        let ke = mtl.unknown_param.get("map_Ke").map(String::as_str);
        let emission = self.map(ke, "map_Ke", Texels::Colour, at, warnings)?;
        let normal = self.normal_map(mtl, &mut material, at, warnings)?;
        let maps = TermMaps {
            // The colour map scales the ambient term already: the same file again is no map of its own.
            ambient: ambient.filter(|(p, _)| colour.as_ref().is_none_or(|(c, _)| c != p)).map(|(_, t)| t),
            emission: emission.map(|(_, t)| t),
            normal,
            metal_rough: None,
        };
        let mask = self.map(mtl.dissolve_texture.as_deref(), "map_d", Texels::Colour, at, warnings)?;
        let transparency = mtl.unknown_param.get("Tr").and_then(|v| v.split_whitespace().next()?.parse::<f32>().ok());
        let (d, keyword) = match (mtl.dissolve, transparency) {
            (Some(d), _) => (d, "d"),
            (None, Some(tr)) => (1.0 - tr, "Tr"),
            (None, None) => (1.0, "d"),
        };
        if !(0.0..=1.0).contains(&d) {
            warnings.push(at.at(keyword, &format!("{keyword} gives an opacity of {d}, outside [0, 1]; clamped")));
        }
        let d = d.clamp(0.0, 1.0);
        let texture = match (colour, mask) {
            (colour, Some((mask_path, mask))) => {
                let key = (colour.as_ref().map(|(p, _)| p.clone()), mask_path);
                let joined = self.joined.entry(key).or_insert_with(|| {
                    Arc::new(match &colour {
                        Some((_, c)) => c.with_alpha_from(&mask),
                        None => Texture::white_with_alpha(&mask),
                    })
                });
                Some(joined.clone())
            }
            (colour, None) => colour.map(|(_, c)| c),
        };
        if texture.as_ref().is_some_and(|t| t.has_alpha()) {
            material.alpha_cutoff = MTL_ALPHA_CUTOFF;
            material.opacity = d;
            // Cut-outs are leaves, fences, chains: thin sheets seen from both sides (MTL has no flag for it).
            material.double_sided = true;
            if d < MTL_ALPHA_CUTOFF {
                let what =
                    format!("{keyword} {d} is below the alpha test's {MTL_ALPHA_CUTOFF}: the part is cut out whole");
                warnings.push(at.at(keyword, &what));
            }
        } else if d < 1.0 {
            let what = format!(
                "{keyword} {d} (translucency) is drawn opaque: shadelab draws cut-outs (a map_d mask or a map_Kd \
                 with alpha), not blending"
            );
            warnings.push(at.at(keyword, &what));
        }
        Ok((material, texture, maps))
    }

    /// The normal map of `mtl`: its `norm` statement (the PBR extension's normal map) or a `map_Bump` / `bump`
    /// that holds one — a grey `map_Bump` is a height map, which is not drawn (a warning says so); `-bm` scales
    /// the map's bend.
    fn normal_map(
        &mut self,
        mtl: &tobj::Material,
        material: &mut Material,
        at: &Statements<'_>,
        warnings: &mut Vec<String>,
    ) -> Result<Option<Arc<Texture>>, SceneError> {
        let (statement, keyword) = match (mtl.unknown_param.get("norm"), &mtl.normal_texture) {
            (Some(norm), _) => (norm.as_str(), "norm"),
            (None, Some(bump)) => {
                // tobj reads all three spellings into one field; the one the file uses names it in messages.
                let spelling = ["bump", "map_bump"].into_iter().find(|k| at.lines.is_some_and(|l| l.contains_key(*k)));
                (bump.as_str(), spelling.unwrap_or("map_Bump"))
            }
            (None, None) => return Ok(None),
        };
        let Some((_, map)) = self.map(Some(statement), keyword, Texels::Data, at, warnings)? else { return Ok(None) };
        let (_, options) = texture_map(statement);
        if let Some(bm) = options.iter().find_map(|o| o.strip_prefix("-bm ")).and_then(|v| v.parse::<f32>().ok()) {
            material.normal_scale = bm.clamp(-10.0, 10.0);
        }
        if keyword != "norm" && map.is_grey() {
            let what = format!(
                "{keyword} is a grey height map, which shadelab does not draw (it draws normal maps: `norm`, or a \
                 {keyword} of one)"
            );
            warnings.push(at.at(keyword, &what));
            return Ok(None);
        }
        Ok(Some(map))
    }

    /// The texture a map statement names (its path and the image), read once per file (as colour or as data).
    fn map(
        &mut self,
        statement: Option<&str>,
        keyword: &str,
        texels: Texels,
        at: &Statements<'_>,
        warnings: &mut Vec<String>,
    ) -> Result<Option<(PathBuf, Arc<Texture>)>, SceneError> {
        let Some(statement) = statement else { return Ok(None) };
        let (file, options) = texture_map(statement);
        // A normal map's -bm is its scale (normal_map reads it), the colour map's -s and -o map the part's texture
        // coordinates (uv_map); every other option is named and ignored.
        let applied = |o: &&String| {
            (texels == Texels::Data && o.starts_with("-bm "))
                || (keyword == "map_Kd" && (o.starts_with("-s ") || o.starts_with("-o ")))
        };
        let ignored: Vec<&String> = options.iter().filter(|o| !applied(o)).collect();
        if !ignored.is_empty() {
            let list: Vec<&str> = ignored.iter().map(|o| o.as_str()).collect();
            let what = if keyword == "map_Kd" {
                format!("{keyword} options {} are not supported and are ignored", list.join(" "))
            } else {
                format!(
                    "{keyword} options {} are not supported and are ignored (its texture coordinates are map_Kd's)",
                    list.join(" ")
                )
            };
            warnings.push(at.at(keyword, &what));
        }
        let path = match crate::util::beside(at.dir, &file) {
            Ok(p) => p,
            Err(e) => {
                warnings.push(at.at(keyword, &format!("{keyword} {e}; drawn without it")));
                return Ok(None);
            }
        };
        if let Some(cached) = self.files.get(&(path.clone(), texels)) {
            return Ok(cached.clone().map(|t| (path, t)));
        }
        let loaded = match Texture::load_as(&path, texels) {
            Ok(t) => Some(Arc::new(t)),
            Err(TextureError::TooLarge(e)) => {
                return Err(SceneError::at(at.file, None, format!("material {:?}: {e}", at.material)));
            }
            Err(TextureError::Unreadable(e)) => {
                let fallback = match keyword {
                    "map_d" => "drawn without the mask",
                    "map_Kd" => "using m_diff",
                    _ => "drawn without the map",
                };
                warnings.push(at.at(keyword, &format!("{e}; {fallback}")));
                None
            }
        };
        self.files.insert((path.clone(), texels), loaded.clone());
        Ok(loaded.map(|t| (path, t)))
    }
}

/// The map of texture coordinates a material's colour map's `-s` (scale) and `-o` (offset) options give, as an
/// affine map of the part's image-space coordinates (v down: OBJ's u s + o, v s + o with v flipped on both
/// sides); `None` without them.
pub fn uv_map(mtl: &tobj::Material) -> Option<glam::Affine2> {
    let (_, options) = texture_map(mtl.diffuse_texture.as_deref()?);
    let pair = |flag: &str, default: f32| {
        options.iter().find_map(|o| o.strip_prefix(flag)).map(|rest| {
            let mut v = rest.split_whitespace().map(|w| w.parse::<f32>().ok().filter(|x| x.is_finite()));
            let u = v.next().flatten().unwrap_or(default);
            glam::Vec2::new(u, v.next().flatten().unwrap_or(u))
        })
    };
    let (scale, offset) = (pair("-s ", 1.0), pair("-o ", 0.0));
    if scale.is_none() && offset.is_none() {
        return None;
    }
    let (s, o) = (scale.unwrap_or(glam::Vec2::ONE), offset.unwrap_or(glam::Vec2::ZERO));
    Some(glam::Affine2::from_scale_angle_translation(s, 0.0, glam::Vec2::new(o.x, 1.0 - s.y - o.y)))
}

/// A texture statement's file name and its options (`map_Kd -s 2 2 1 -bm 0.5 wood.png`): the options of the MTL
/// format with their arguments are split off (`-o`, `-s`, `-t` take one to three numbers); what is left is the
/// file name, spaces included.
fn texture_map(statement: &str) -> (String, Vec<String>) {
    let words: Vec<&str> = statement.split_whitespace().collect();
    let mut options = Vec::new();
    let mut i = 0;
    while i < words.len() {
        let fixed = match words[i] {
            "-blendu" | "-blendv" | "-boost" | "-texres" | "-clamp" | "-bm" | "-imfchan" | "-type" | "-cc" => 1,
            "-mm" => 2,
            "-o" | "-s" | "-t" => 0,
            _ => break,
        };
        let mut end = i + 1 + fixed;
        if fixed == 0 {
            while end < words.len() && end < i + 4 && words[end].parse::<f64>().is_ok() {
                end += 1;
            }
        }
        let end = end.min(words.len());
        options.push(words[i..end].join(" "));
        i = end;
    }
    (words[i..].join(" "), options)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texture_statements_split_options_from_the_file_name() {
        assert_eq!(texture_map("wood.png"), ("wood.png".into(), vec![]));
        assert_eq!(texture_map("my wood.png"), ("my wood.png".into(), vec![]));
        assert_eq!(texture_map("-s 2 2 1 wood.png"), ("wood.png".into(), vec!["-s 2 2 1".to_string()]));
        let (file, options) = texture_map("-o 0.5 -bm 0.3 -mm 0 1 -clamp on w.png");
        let expected: Vec<String> = ["-o 0.5", "-bm 0.3", "-mm 0 1", "-clamp on"].map(String::from).into();
        assert_eq!((file.as_str(), options), ("w.png", expected));
    }
}
