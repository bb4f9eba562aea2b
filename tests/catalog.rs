//! The claims catalog is well formed: every file loads, names a registered
//! checker, has both tiers, and every claim of the spec named by issues 2-6 is present.

use umbra::claims::{default_catalog_dir, load_catalog, registry};

#[test]
fn catalog_is_well_formed() {
    let claims = load_catalog(&default_catalog_dir()).unwrap();
    for c in &claims {
        assert!(
            registry::lookup(&c.checker).is_some(),
            "{}: checker {} is not registered",
            c.id,
            c.checker
        );
        assert!(
            c.tiers.contains_key("quick") && c.tiers.contains_key("full"),
            "{}: needs quick and full tiers",
            c.id
        );
        assert!(!c.statement.trim().is_empty());
    }
    for id in [
        "hadamard-01-bound",
        "hadamard-circulant-core",
        "dmbc-spectrum",
        "hadamard-attained-iff",
        "paley-euler",
        "phase-array-flat",
        "quartic-octic-flat",
        "xor-2d-flat",
        "maxdet-table",
        "greedy-gap",
        "satellites",
        "pinhole-mi",
        "sf-limit-iid",
        "random-onoff-limit",
        "random-uniform-limit",
        "pstar",
        "uniform-vs-onoff",
        "random-onoff-correlated",
        "beta-raises-pstar",
        "grey-entries-conjecture",
        "sf-vs-random-reconstruction",
        "mse-mi-agree",
        "ura-menu-near-optimal",
        "effective-pixels",
        "stretched-vs-averaged",
        "depth-robust",
        "near-field-switch",
        "pinhole-optimal-size",
        "szego-parter",
        "nonplanar-occluder",
        "separable-rank1",
        "equivalent-occluders",
        "flat-glass",
        "edge-vs-pinhole",
        "paraxial-16pct",
        "half-light",
    ] {
        assert!(claims.iter().any(|c| c.id == id), "missing claim {id}");
    }
}

#[test]
fn malformed_claim_files_are_rejected_with_the_file_name() {
    let dir = std::env::temp_dir().join(format!("umbra-catalog-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("broken.toml"), "id = \"broken\"\nsection = 3\n").unwrap();
    let err = load_catalog(&dir).unwrap_err().to_string();
    assert!(err.contains("broken.toml"), "{err}");
    std::fs::write(dir.join("broken.toml"), "id = \"other\"\nsection = \"1\"\ntitle = \"t\"\nstatement = \"s\"\nkind = \"exact\"\nchecker = \"x\"\n[tiers.quick]\n").unwrap();
    let err = load_catalog(&dir).unwrap_err().to_string();
    assert!(err.contains("must equal the file name"), "{err}");
}
