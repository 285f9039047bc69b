//! meshcat commands as meshcat-python sends them: msgpack maps with
//! `type` and `path` (`set_object` with a three.js object in the JSON
//! format of its `ObjectLoader`, `set_transform` with a column-major 4×4
//! `matrix`, `delete`), and the few shapes the studio draws.
//!
//! The studio's robot moves groups (an arm's path) and puts its shapes at
//! their children (`…/link`, `…/flag`), so a shape's own placement within
//! its group stays as drawn while the group turns.

use bytes::Bytes;
use serde_json::{Value, json};

/// A column-major 4×4 matrix, as three.js's `Matrix4.fromArray` reads it.
pub type Matrix = [f64; 16];

pub const IDENTITY: Matrix = [
    1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
];

/// A translation.
pub fn translation(t: [f64; 3]) -> Matrix {
    let mut m = IDENTITY;
    m[12..15].copy_from_slice(&t);
    m
}

/// A rotation by `angle` (radians) about the y axis, then a translation.
pub fn rotation_y(angle: f64, t: [f64; 3]) -> Matrix {
    let (s, c) = angle.sin_cos();
    [
        c, 0.0, -s, 0.0, 0.0, 1.0, 0.0, 0.0, s, 0.0, c, 0.0, t[0], t[1], t[2], 1.0,
    ]
}

/// A rotation by `angle` about the x axis, then a translation.
pub fn rotation_x(angle: f64, t: [f64; 3]) -> Matrix {
    let (s, c) = angle.sin_cos();
    [
        1.0, 0.0, 0.0, 0.0, 0.0, c, s, 0.0, 0.0, -s, c, 0.0, t[0], t[1], t[2], 1.0,
    ]
}

/// A rotation by `angle` about the z axis, then a translation.
pub fn rotation_z(angle: f64, t: [f64; 3]) -> Matrix {
    let (s, c) = angle.sin_cos();
    [
        c, s, 0.0, 0.0, -s, c, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, t[0], t[1], t[2], 1.0,
    ]
}

/// `a · b` (column-major, as three.js keeps them): `b` applied first.
pub fn multiply(a: &Matrix, b: &Matrix) -> Matrix {
    let mut m = [0.0; 16];
    for col in 0..4 {
        for row in 0..4 {
            m[col * 4 + row] = (0..4).map(|k| a[k * 4 + row] * b[col * 4 + k]).sum();
        }
    }
    m
}

/// Where `m` takes the point `p`.
pub fn apply_to_point(m: &Matrix, p: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|row| m[row] * p[0] + m[4 + row] * p[1] + m[8 + row] * p[2] + m[12 + row])
}

fn pack(command: &Value) -> Bytes {
    // A map of strings, numbers and lists always packs.
    Bytes::from(rmp_serde::to_vec_named(command).expect("JSON values pack as msgpack"))
}

/// The kind, path and bytes of a command.
pub type Command = (&'static str, String, Bytes);

pub fn set_object(path: &str, object: Value) -> Command {
    let data = pack(&json!({"type": "set_object", "path": path, "object": object}));
    ("set_object", path.to_string(), data)
}

pub fn set_transform(path: &str, matrix: &Matrix) -> Command {
    let data = pack(&json!({"type": "set_transform", "path": path, "matrix": matrix.to_vec()}));
    ("set_transform", path.to_string(), data)
}

/// Sets `property` of the node at `path` (a camera's `position`, an object's `visible`).
pub fn set_property(path: &str, property: &str, value: Value) -> Command {
    let data =
        pack(&json!({"type": "set_property", "path": path, "property": property, "value": value}));
    ("set_property", path.to_string(), data)
}

pub fn delete(path: &str) -> Command {
    let data = pack(&json!({"type": "delete", "path": path}));
    ("delete", path.to_string(), data)
}

/// A three.js geometry: `{"type": "BoxGeometry", "width", …}` and the like.
#[derive(Debug, Clone, Copy)]
pub enum Shape {
    Box([f64; 3]),
    Sphere(f64),
    /// Radius and height, along the object's y axis (three.js's way).
    Cylinder(f64, f64),
}

/// One mesh of `shape` in a flat colour (`0xRRGGBB`), placed by `matrix`
/// within its node; `id` makes the uuids (unique per scene).
pub fn mesh(id: &str, shape: &Shape, colour: u32, matrix: &Matrix) -> Value {
    let geometry = match shape {
        Shape::Box([w, h, d]) => {
            json!({"uuid": format!("{id}-g"), "type": "BoxGeometry", "width": w, "height": h, "depth": d})
        }
        Shape::Sphere(r) => json!({"uuid": format!("{id}-g"), "type": "SphereGeometry",
            "radius": r, "widthSegments": 24, "heightSegments": 16}),
        Shape::Cylinder(r, h) => json!({"uuid": format!("{id}-g"), "type": "CylinderGeometry",
            "radiusTop": r, "radiusBottom": r, "height": h, "radialSegments": 24}),
    };
    json!({
        "metadata": {"version": 4.5, "type": "Object"},
        "geometries": [geometry],
        "materials": [{"uuid": format!("{id}-m"), "type": "MeshLambertMaterial", "color": colour}],
        "object": {"uuid": id, "type": "Mesh", "geometry": format!("{id}-g"),
            "material": format!("{id}-m"), "matrix": matrix.to_vec()},
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotations_compose_as_three_js_multiplies_them() {
        let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12);
        let quarter = std::f64::consts::FRAC_PI_2;
        // A quarter turn about z takes x to y; about x takes y to z.
        assert!(close(
            apply_to_point(&rotation_z(quarter, [0.0; 3]), [1.0, 0.0, 0.0]),
            [0.0, 1.0, 0.0]
        ));
        assert!(close(
            apply_to_point(&rotation_x(quarter, [0.0; 3]), [0.0, 1.0, 0.0]),
            [0.0, 0.0, 1.0]
        ));
        // The right factor goes first: turn about z, then move by (0, 0, 2).
        let m = multiply(
            &translation([0.0, 0.0, 2.0]),
            &rotation_z(quarter, [0.0; 3]),
        );
        assert!(close(apply_to_point(&m, [1.0, 0.0, 0.0]), [0.0, 1.0, 2.0]));
        assert_eq!(multiply(&IDENTITY, &m), m);
    }

    #[test]
    fn commands_are_msgpack_maps_with_type_and_path() {
        let (kind, path, data) = set_transform("/meshcat/arm", &translation([1.0, 2.0, 3.0]));
        assert_eq!((kind, path.as_str()), ("set_transform", "/meshcat/arm"));
        let back: Value = rmp_serde::from_slice(&data).unwrap();
        assert_eq!(back["type"], "set_transform");
        assert_eq!(back["path"], "/meshcat/arm");
        assert_eq!(back["matrix"][12], 1.0);
        assert_eq!(back["matrix"][14], 3.0);
        let (_, _, data) = set_object(
            "/meshcat/b",
            mesh("b", &Shape::Sphere(0.1), 0xff0000, &IDENTITY),
        );
        let back: Value = rmp_serde::from_slice(&data).unwrap();
        assert_eq!(back["object"]["geometries"][0]["type"], "SphereGeometry");
        assert_eq!(back["object"]["object"]["material"], "b-m");
    }

    #[test]
    fn a_quarter_turn_about_y_takes_x_to_minus_z() {
        let m = rotation_y(std::f64::consts::FRAC_PI_2, [0.0; 3]);
        // Column 0 is where x goes.
        assert!((m[0]).abs() < 1e-12 && (m[2] + 1.0).abs() < 1e-12);
    }
}
