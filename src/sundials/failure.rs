//! SUNDIALS failure flags as [`FailureKind`]s with a hint of what to try.

use super::callback::{CallbackFailure, Outcome};
use crate::problem::EvalError;
use crate::solver::FailureKind;
use std::ffi::c_int;

/// The integrator a flag came from (the flag values of CVODE and IDA differ).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    Cvode,
    Ida,
}

/// What went wrong and what to try, for a negative return of `CVode`/`IDASolve`.
///
/// A failure recorded by a callback takes precedence over the flag: the flag then only
/// says that SUNDIALS gave up because of it. `max_steps` is the step budget of the run.
pub fn describe(
    source: Source,
    flag: c_int,
    outcome: &Outcome,
    max_steps: u64,
    sundials_message: Option<&str>,
) -> (FailureKind, String) {
    let (kind, mut hint) = match &outcome.failure {
        Some(CallbackFailure::Panic(msg)) => (
            FailureKind::Other(format!("a callback panicked: {msg}")),
            "This is a bug in drumline; please report it with the case file.".to_string(),
        ),
        Some(CallbackFailure::Eval(e)) => (FailureKind::Eval(e.clone()), eval_hint(e)),
        None => from_flag(source, flag, outcome, max_steps),
    };
    if let Some(msg) = sundials_message {
        hint.push_str(&format!(" (SUNDIALS: {})", msg.trim()));
    }
    (kind, hint)
}

fn eval_hint(e: &EvalError) -> String {
    match e {
        EvalError::NonFinite { .. } => "The solution diverged (unrecoverable). Try tighter \
            tolerances (smaller solver.rtol, solver.atol_q, solver.atol_p), a smaller \
            solver.max_step, or a smaller solver.initial_step; check the case for a \
            physically unstable setup."
            .to_string(),
        EvalError::Singular { what, .. } if *what == "mass matrix" => "The mass matrix is \
            singular: check cable.mass_per_length, the end mass and the cable length \
            (model.min_length)."
            .to_string(),
        EvalError::Singular { .. } => "The Newton matrix stayed singular even for small \
            steps. Try a smaller solver.max_step or solver.initial_step."
            .to_string(),
    }
}

fn from_flag(
    source: Source,
    flag: c_int,
    outcome: &Outcome,
    max_steps: u64,
) -> (FailureKind, String) {
    use sundials_sys as s;
    let last_recoverable = outcome
        .recoverable
        .as_ref()
        .map(|e| format!(" The last recoverable evaluation failure was: {e}."))
        .unwrap_or_default();
    let too_much_work = match source {
        Source::Cvode => s::CV_TOO_MUCH_WORK,
        Source::Ida => s::IDA_TOO_MUCH_WORK,
    };
    let too_much_acc = match source {
        Source::Cvode => s::CV_TOO_MUCH_ACC,
        Source::Ida => s::IDA_TOO_MUCH_ACC,
    };
    let err_fail = match source {
        Source::Cvode => s::CV_ERR_FAILURE,
        Source::Ida => s::IDA_ERR_FAIL,
    };
    let conv_fail = match source {
        Source::Cvode => s::CV_CONV_FAILURE,
        Source::Ida => s::IDA_CONV_FAIL,
    };
    let linear = match source {
        Source::Cvode => [s::CV_LINIT_FAIL, s::CV_LSETUP_FAIL, s::CV_LSOLVE_FAIL],
        Source::Ida => [s::IDA_LINIT_FAIL, s::IDA_LSETUP_FAIL, s::IDA_LSOLVE_FAIL],
    };
    let eval = match source {
        Source::Cvode => vec![
            s::CV_RHSFUNC_FAIL,
            s::CV_FIRST_RHSFUNC_ERR,
            s::CV_REPTD_RHSFUNC_ERR,
            s::CV_UNREC_RHSFUNC_ERR,
        ],
        Source::Ida => vec![s::IDA_RES_FAIL, s::IDA_REP_RES_ERR, s::IDA_FIRST_RES_FAIL],
    };
    let input = match source {
        Source::Cvode => vec![s::CV_ILL_INPUT, s::CV_TOO_CLOSE, s::CV_BAD_T],
        Source::Ida => vec![s::IDA_ILL_INPUT, s::IDA_BAD_T, s::IDA_BAD_EWT],
    };
    let smaller_steps = "Try a smaller solver.initial_step or solver.max_step, or tighter \
        tolerances (solver.rtol)";
    if flag == too_much_work {
        (
            FailureKind::TooManySteps(max_steps),
            "Raise solver.max_steps, or loosen the tolerances (solver.rtol, solver.atol_q, \
             solver.atol_p) if the run is needlessly accurate."
                .into(),
        )
    } else if flag == too_much_acc {
        (
            FailureKind::Other("the requested accuracy is beyond machine precision".into()),
            "Loosen the tolerances (solver.rtol, solver.atol_q, solver.atol_p).".into(),
        )
    } else if flag == err_fail {
        (
            FailureKind::ErrorTest,
            format!(
                "The local error test failed repeatedly at the minimum step: the solution is \
                 not smooth here. {smaller_steps}; for CVODE a lower solver.max_order or \
                 solver.stab_lim_det = true can help.{last_recoverable}"
            ),
        )
    } else if flag == conv_fail {
        (
            FailureKind::Convergence,
            format!(
                "Newton's iteration failed repeatedly at the minimum step. {smaller_steps}.\
                 {last_recoverable}"
            ),
        )
    } else if linear.contains(&flag) {
        (
            FailureKind::LinearSolver,
            format!("{smaller_steps}.{last_recoverable}"),
        )
    } else if eval.contains(&flag) {
        let kind = match &outcome.recoverable {
            Some(e) => FailureKind::Eval(e.clone()),
            None => FailureKind::Other(format!("the model evaluation failed (flag {flag})")),
        };
        (
            kind,
            format!("The model could not be evaluated repeatedly. {smaller_steps}."),
        )
    } else if input.contains(&flag) {
        (
            FailureKind::Input(format!("flag {flag}")),
            "Check solver.t_end, output.interval and the tolerances (all must be positive).".into(),
        )
    } else {
        (
            FailureKind::Other(format!("SUNDIALS flag {flag}")),
            "Unexpected SUNDIALS failure; please report it with the case file.".into(),
        )
    }
}
