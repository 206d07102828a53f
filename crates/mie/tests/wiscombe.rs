//! Published Lorenz-Mie test cases: Wiscombe's MIEV0 test suite (NCAR/TN-140+STR, 1979/1996)
//! and Bohren & Huffman 1983, Appendix A, from tests/data/wiscombe_cases.json.
//!
//! The file gives m as n − ik and S₁, S₂ in MIEV0's convention, the complex conjugates of
//! Bohren–Huffman's (our) m and S.

use serde_json::Value;
use turbid_mie::{AngleSet, Complex64 as C64, Series, Sphere};

fn cases() -> Vec<Value> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/wiscombe_cases.json"
    ))
    .unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    v["cases"].as_array().unwrap().clone()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

/// Half a unit in the last printed digit of `published`, taken as 7 significant digits
/// (the precision of every value in the file but g).
fn half_ulp7(published: f64) -> f64 {
    0.5 * 10f64.powf(published.abs().log10().floor() - 6.0)
}

#[test]
fn wiscombe_efficiencies_and_g() {
    for c in cases() {
        let id = c["id"].as_str().unwrap();
        let m = C64::new(f(&c["m"][0]), -f(&c["m"][1])); // n − ik → n + ik
        let x = f(&c["x"]);
        let q = Series::of(&Sphere::from_size_parameter(m, x)).cross_sections();
        // MIEV0 switched to a small-particle series below x = 0.1, good to ~1e-6 relative.
        let small = x < 0.1;
        for (name, got) in [("Qext", q.q_ext), ("Qsca", q.q_sca)] {
            let want = f(&c[name]);
            let tol = if small {
                2e-6 * want
            } else if id.starts_with("BH") {
                0.5e-5
            } else {
                half_ulp7(want) * 1.01
            };
            assert!((got - want).abs() <= tol, "{id} {name}: {got} vs {want}");
        }
        let g = f(&c["g"]);
        // The file's g is MIEV0's g·Qsca / Qsca, both printed to 7 digits: good to ~1e-6.
        let tol = if id.starts_with("BH") {
            0.5e-5
        } else if small {
            2e-6 * g.abs()
        } else {
            1e-6 * g.abs()
        };
        assert!((q.g - g).abs() <= tol, "{id} g: {} vs {g}", q.g);
    }
}

/// g to full precision from miepython 3.3 (`efficiencies_mx`, its full series for x ≥ 0.1), an
/// independent implementation: (id, g).
const MIEPYTHON_G: [(&str, f64); 8] = [
    ("MIEV0-7", 0.8964725543469442),
    ("MIEV0-9", 0.18451734695272975),
    ("MIEV0-10", 0.8689592720021941),
    ("MIEV0-14", 0.19213639589188627),
    ("MIEV0-15", 0.8502519976527821),
    ("MIEV0-17", -0.11066436104552768),
    ("MIEV0-18", 0.5562154841119823),
    ("BH-appendixA-BHMIE", 0.6331367580408945),
];

#[test]
fn g_agrees_with_miepython_to_full_precision() {
    for c in cases() {
        let id = c["id"].as_str().unwrap();
        let Some(&(_, g)) = MIEPYTHON_G.iter().find(|(k, _)| *k == id) else {
            continue;
        };
        let m = C64::new(f(&c["m"][0]), -f(&c["m"][1]));
        let q = Series::of(&Sphere::from_size_parameter(m, f(&c["x"]))).cross_sections();
        assert!((q.g - g).abs() <= 1e-11 * g.abs(), "{id}: {} vs {g}", q.g);
    }
}

#[test]
fn wiscombe_amplitudes() {
    for c in cases() {
        let id = c["id"].as_str().unwrap();
        let Some(angles) = c["angles_deg"].as_array() else {
            continue;
        };
        let m = C64::new(f(&c["m"][0]), -f(&c["m"][1]));
        let x = f(&c["x"]);
        let s = Series::of(&Sphere::from_size_parameter(m, x));
        let deg: Vec<f64> = angles.iter().map(f).collect();
        let set = AngleSet::from_degrees(&deg);
        let mut s1 = vec![C64::new(0.0, 0.0); deg.len()];
        let mut s2 = s1.clone();
        s.amplitudes(&set, &mut s1, &mut s2);
        for (i, &theta) in deg.iter().enumerate() {
            for (name, got) in [("S1", s1[i]), ("S2", s2[i])] {
                let want = C64::new(f(&c[name][i][0]), -f(&c[name][i][1])); // MIEV0 S = conj(BH S)
                                                                            // Each part to its printed digits, relative to the modulus (a part many orders
                                                                            // below the other is rounding noise of the published run).
                let tol = if x < 0.1 {
                    1e-2 * want.norm()
                } else {
                    1.01 * half_ulp7(want.norm()) * 2.0
                };
                assert!(
                    (got - want).norm() <= tol,
                    "{id} {name}({theta}°): {got} vs {want}"
                );
            }
        }
    }
}
