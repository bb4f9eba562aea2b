//! The claims catalogue is well formed (every file loads and validates under both tiers, names
//! a registered checker, and every claim of the spec is present), malformed claim files are bad
//! input with the file named, and the runner's rules hold: readings are expanded with the
//! primary first, split readings give `depends-on-reading`, errors and panics are `open`.

use std::path::PathBuf;
use umbra::claims::catalog::{Claim, Declared, ReadingAxis, ReadingOption};
use umbra::claims::registry::{lookup, Entry};
use umbra::claims::runner::{combine, validate, ReadingResult};
use umbra::claims::{default_catalog_dir, load_catalog, ClaimError, Kind, Outcome, Verdict};

fn catalog() -> Vec<Claim> {
    load_catalog(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(default_catalog_dir())).unwrap()
}

#[test]
fn catalog_is_well_formed_and_complete() {
    let claims = catalog();
    for tier in ["quick", "full"] {
        validate(&claims, tier).unwrap_or_else(|e| panic!("{tier}: {e}"));
    }
    for c in &claims {
        assert!(
            lookup(&c.checker).is_some(),
            "{}: checker {} is not registered",
            c.id,
            c.checker
        );
        assert!(
            !c.statement.trim().is_empty() && !c.method.trim().is_empty(),
            "{}",
            c.id
        );
        for d in c.params.values() {
            assert!(!d.why.trim().is_empty(), "{}: a [params] entry without a reason", c.id);
        }
        // "Seed" means only a random seed: the thesis is called the thesis.
        for text in [&c.statement, &c.title, &c.method] {
            for bad in ["the seed ", "the seed's", "The seed", "seed 3.", "seed 1.", "seed 4."] {
                assert!(!text.contains(bad), "{}: {bad:?}: call it the thesis", c.id);
            }
        }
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

/// The seven cases of the outside review are decided under declared readings.
#[test]
fn reviewed_claims_declare_their_readings() {
    let claims = catalog();
    let axes = |id: &str| -> Vec<String> {
        claims
            .iter()
            .find(|c| c.id == id)
            .unwrap()
            .readings
            .iter()
            .map(|a| a.axis.clone())
            .collect()
    };
    assert!(axes("beta-raises-pstar").contains(&"normalisation".to_string()));
    assert!(axes("edge-vs-pinhole").contains(&"shot noise".to_string()));
    assert!(axes("pinhole-optimal-size").contains(&"shot noise".to_string()));
    assert!(axes("paraxial-16pct").contains(&"reference".to_string()));
    assert!(axes("szego-parter").contains(&"gap".to_string()));
    assert!(axes("depth-robust").contains(&"effective pixels".to_string()));
    // The primary reading of the shot-noise axis is the thesis' J = 0 (3.13).
    let c = claims.iter().find(|c| c.id == "edge-vs-pinhole").unwrap();
    let r = &c.readings()[0];
    assert!(r.primary && r.name == "J = 0", "{r:?}");
}

fn write_dir(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("umbra-catalog-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (f, text) in files {
        std::fs::write(dir.join(f), text).unwrap();
    }
    dir
}

const HEAD: &str = "section = \"1.3\"\ntitle = \"t\"\nstatement = \"s\"\nkind = \"exact\"\nchecker = \"half_light\"\n";

#[test]
fn malformed_claim_files_are_rejected_with_the_file_name() {
    let dir = write_dir("broken", &[("broken.toml", "id = \"broken\"\nsection = 3\n")]);
    let err = load_catalog(&dir).unwrap_err().to_string();
    assert!(err.contains("broken.toml"), "{err}");
    let dir = write_dir(
        "other",
        &[(
            "broken.toml",
            &format!("id = \"other\"\n{HEAD}[tiers.quick]\n[tiers.full]\n"),
        )],
    );
    let err = load_catalog(&dir).unwrap_err().to_string();
    assert!(err.contains("must equal the file name"), "{err}");
    // An empty catalogue is an error, not an empty table.
    let dir = write_dir("empty", &[]);
    assert!(matches!(load_catalog(&dir), Err(ClaimError::Empty(_))));
}

#[test]
fn parameter_mistakes_are_bad_input_before_anything_runs() {
    let ok = "[params]\nheights = { value = [1.0], why = \"w\" }\nfinite = { value = [[1.0, 3.0]], why = \"w\" }\ntolerance = { value = 1e-9, why = \"w\" }\n[tiers.quick]\n[tiers.full]\n";
    let dir = write_dir("ok", &[("a.toml", &format!("id = \"a\"\n{HEAD}{ok}"))]);
    validate(&load_catalog(&dir).unwrap(), "quick").unwrap();
    // Misspelt key, missing key, wrong type, a key given twice, a value without a reason.
    for (label, body) in [
        ("unknown", ok.replace("tolerance", "tolerence")),
        ("missing", ok.replace("tolerance = { value = 1e-9, why = \"w\" }\n", "")),
        ("type", ok.replace("value = 1e-9", "value = \"small\"")),
        (
            "twice",
            ok.replace("[tiers.quick]\n", "[tiers.quick]\ntolerance = 1e-3\n"),
        ),
    ] {
        let dir = write_dir(label, &[("a.toml", &format!("id = \"a\"\n{HEAD}{body}"))]);
        let claims = load_catalog(&dir).unwrap();
        let e = validate(&claims, "quick").unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("a.toml"), "{label}: {e}");
    }
    let dir = write_dir(
        "nowhy",
        &[(
            "a.toml",
            &format!(
                "id = \"a\"\n{HEAD}{}",
                ok.replace("why = \"w\" }\nfinite", "why = \" \" }\nfinite")
            ),
        )],
    );
    assert!(load_catalog(&dir).is_err());
    let dir = write_dir(
        "checker",
        &[(
            "a.toml",
            &format!("id = \"a\"\n{}{ok}", HEAD.replace("half_light", "no_such")),
        )],
    );
    let e = validate(&load_catalog(&dir).unwrap(), "quick").unwrap_err();
    assert!(e.to_string().contains("not registered"), "{e}");
}

fn claim_with(readings: Vec<ReadingAxis>) -> Claim {
    Claim {
        id: "x".into(),
        section: "1".into(),
        title: "t".into(),
        statement: "s".into(),
        kind: Kind::Exact,
        checker: "half_light".into(),
        method: "m".into(),
        expected: None,
        params: [(
            "tolerance".to_string(),
            Declared {
                value: toml::Value::Float(1e-9),
                why: "w".into(),
            },
        )]
        .into(),
        readings,
        tiers: [
            ("quick".to_string(), toml::Table::new()),
            ("full".to_string(), toml::Table::new()),
        ]
        .into_iter()
        .collect(),
    }
}

fn axis(name: &str, options: &[(&str, bool, i64)]) -> ReadingAxis {
    ReadingAxis {
        axis: name.into(),
        question: "q".into(),
        options: options
            .iter()
            .map(|&(n, p, v)| ReadingOption {
                name: n.into(),
                primary: p,
                why: "w".into(),
                set: [(name.to_string(), toml::Value::Integer(v))].into_iter().collect(),
            })
            .collect(),
    }
}

#[test]
fn readings_expand_as_a_product_with_the_primary_first() {
    let c = claim_with(vec![
        axis("a", &[("a1", false, 1), ("a0", true, 0)]),
        axis("b", &[("b0", true, 0), ("b1", false, 1)]),
    ]);
    c.validate().unwrap();
    let r = c.readings();
    let names: Vec<&str> = r.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(names, vec!["a0; b0", "a0; b1", "a1; b0", "a1; b1"]);
    assert!(r[0].primary && r[1..].iter().all(|x| !x.primary));
    let t = c.parameters("quick", &r[3]).unwrap();
    assert_eq!((t["a"].as_integer(), t["b"].as_integer()), (Some(1), Some(1)));
    // Exactly one primary per axis.
    let bad = claim_with(vec![axis("a", &[("a0", true, 0), ("a1", true, 1)])]);
    assert!(bad.validate().is_err());
    let none = claim_with(vec![axis("a", &[("a0", false, 0), ("a1", false, 1)])]);
    assert!(none.validate().is_err());
}

fn rr(name: &str, primary: bool, v: Verdict) -> ReadingResult {
    ReadingResult {
        reading: name.into(),
        primary,
        outcome: Outcome::new(v, format!("summary of {name}")),
        expected: None,
        seconds: 0.0,
    }
}

#[test]
fn split_readings_depend_on_reading_and_name_the_split() {
    let (v, s) = combine(&[
        rr("J = 0", true, Verdict::Holds),
        rr("J = W", false, Verdict::HoldsCorrected),
    ]);
    assert_eq!(v, Verdict::DependsOnReading);
    assert!(
        s.contains("J = 0 (primary): holds") && s.contains("J = W: holds-corrected"),
        "{s}"
    );
    let (v, s) = combine(&[rr("a", true, Verdict::Refuted), rr("b", false, Verdict::Refuted)]);
    assert_eq!(v, Verdict::Refuted);
    assert!(s.contains("summary of a") && s.contains("all 2 readings"), "{s}");
}

fn panicking(_: &toml::Table) -> Result<Outcome, ClaimError> {
    panic!("deliberate test panic")
}

fn failing(_: &toml::Table) -> Result<Outcome, ClaimError> {
    Err(ClaimError::Check("deliberate test failure".into()))
}

#[test]
fn errors_and_panics_are_open_never_success() {
    for (f, text) in [
        (
            panicking as fn(&toml::Table) -> Result<Outcome, ClaimError>,
            "deliberate test panic",
        ),
        (failing, "deliberate test failure"),
    ] {
        let e = Entry {
            name: "t",
            validate: |_| Ok(()),
            run: f,
        };
        let o = umbra::claims::runner::run_guarded(e, &toml::Table::new());
        assert_eq!(o.verdict, Verdict::Open);
        assert!(o.summary.contains(text), "{}", o.summary);
    }
}

/// No summary or correction in the checkers is a bare string literal: every finding is built
/// from computed values (`docs/conventions.md`, "Claim files").
#[test]
fn no_finding_is_a_string_literal() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/claims/checks");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let flat: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
        for pat in ["with_correction(\"", ".with_evidence(vec![\""] {
            assert!(!flat.contains(pat), "{}: {pat}", path.display());
        }
        for v in ["Holds", "HoldsCorrected", "Refuted", "Supported"] {
            let pat = format!("Outcome::new(Verdict::{v}, \"");
            assert!(!flat.contains(&pat), "{}: a literal {v} summary", path.display());
        }
    }
}
