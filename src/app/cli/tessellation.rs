//! `--tess`: the tessellations a sweep re-tessellates the scene's shapes at, parsed and checked against the mesh
//! budget before any mesh is built.

use crate::model::scene::Scene;

/// Fails, before any mesh is built, when a `--tess` value would make one of the scene's shapes larger than a mesh
/// may be ([`crate::model::scene::MAX_MESH_BYTES`]).
pub fn check(scene: &Scene, tessellations: &[Option<u32>]) -> anyhow::Result<()> {
    for t in tessellations.iter().flatten() {
        for o in &scene.objects {
            if let Some((shape, _)) = o.shape {
                shape.check_budget(*t).map_err(|e| anyhow::anyhow!("--tess {t}: object {:?}: {e}", o.name))?;
            }
        }
    }
    Ok(())
}

/// Parses `--tess` values: `scene` (the scene's own) or a tessellation in 1..=MAX_TESSELLATION.
pub fn parse(values: &[String]) -> anyhow::Result<Vec<Option<u32>>> {
    let max = crate::model::scene::MAX_TESSELLATION;
    values
        .iter()
        .map(|t| match t.trim() {
            "scene" => Ok(None),
            n => n
                .parse::<u32>()
                .ok()
                .filter(|t| (1..=max).contains(t))
                .map(Some)
                .ok_or_else(|| anyhow::anyhow!("tessellation {n:?} must be `scene` or 1 to {max}")),
        })
        .collect()
}
