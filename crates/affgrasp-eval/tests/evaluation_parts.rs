//! The evaluation cut into parts, each sent through JSON and assembled in reverse order, is the
//! evaluation run whole; parts that miss or repeat objects are refused naming the phase.

use affgrasp_eval::{
    assemble_evaluation, evaluation_parts, run_evaluation, run_evaluation_part, EvalConfig, EvalError, EvalModels, EvalPart,
    EvalPartResult, EvalPhase, NoProgress,
};
use std::path::Path;

fn setup() -> (EvalModels, EvalConfig) {
    let weights = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/weights");
    let config = EvalConfig { objects_per_class: 2, affordance_objects_per_class: 2, meshes: "no-real-meshes-here".into() };
    (EvalModels::load(&weights).unwrap(), config)
}

#[test]
fn parts_through_json_in_any_order_assemble_to_the_whole_evaluation() {
    let (models, config) = setup();
    let whole = run_evaluation(&models, &config, &NoProgress).unwrap();
    let parts = evaluation_parts(&config, 2);
    let per_phase = |phase: EvalPhase| parts.iter().filter(|p| p.phase == phase).count();
    assert!(EvalPhase::ALL.iter().all(|&phase| per_phase(phase) >= 1), "{parts:?}");
    assert!(per_phase(EvalPhase::Thresholds) >= 2 && per_phase(EvalPhase::ClassFullOnFull) >= 2, "{parts:?}");
    let mut results: Vec<(EvalPart, EvalPartResult)> = parts
        .iter()
        .rev()
        .map(|part| {
            let result = run_evaluation_part(&models, &config, part, &NoProgress).unwrap();
            let json = serde_json::to_string(&(part, &result)).unwrap();
            serde_json::from_str(&json).unwrap()
        })
        .collect();
    let assembled = assemble_evaluation(&models, &config, &results, &NoProgress).unwrap();
    assert_eq!(assembled, whole);

    results.pop();
    let missing = assemble_evaluation(&models, &config, &results, &NoProgress).unwrap_err();
    assert!(matches!(&missing, EvalError::Settings(m) if m.contains("thresholds")), "{missing}");
    let first = results[0].clone();
    results.push(first);
    let repeated = assemble_evaluation(&models, &config, &results, &NoProgress).unwrap_err();
    assert!(matches!(repeated, EvalError::Settings(_)), "{repeated}");
}

#[test]
fn a_part_outside_its_phase_is_refused() {
    let (models, config) = setup();
    let part = EvalPart { phase: EvalPhase::ClassFullOnFull, first: 0, end: 10_000 };
    let err = run_evaluation_part(&models, &config, &part, &NoProgress).unwrap_err();
    assert!(err.to_string().contains("class full/full"), "{err}");
}
