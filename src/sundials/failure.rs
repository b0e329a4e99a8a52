//! Why a SUNDIALS run stopped, as data: the callbacks' own failures first, then the return flag.
//! What to tell the user is the caller's (it knows the case).

use super::arkode_ffi as ark;
use super::callback::{CallbackFailure, CallbackRecord};
use std::ffi::c_int;
use sundials_sys as s;

/// What stopped a run. `E` is the system's callback error.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum RunFailure<E> {
    /// A callback panicked (its message); caught at the FFI boundary.
    Panic(String),
    /// A callback failed in a way no smaller step can cure.
    Callback(E),
    /// The step budget is spent.
    TooMuchWork,
    /// The requested accuracy is beyond machine precision.
    TooMuchAccuracy,
    /// The local error test failed repeatedly at the minimum step.
    ErrorTest { last_recoverable: Option<E> },
    /// Newton's iteration failed repeatedly at the minimum step.
    Convergence { last_recoverable: Option<E> },
    /// The linear solver failed unrecoverably.
    LinearSolver { last_recoverable: Option<E> },
    /// The right-hand side or residual failed repeatedly (recoverably each time).
    Evaluation {
        last_recoverable: Option<E>,
        flag: c_int,
    },
    /// SUNDIALS refused an input (a time or a tolerance).
    Input { flag: c_int },
    /// A flag this table does not know.
    Unknown { flag: c_int },
    /// The sample sink failed (its message).
    Output(String),
    /// The linked SUNDIALS is not the intended one.
    Library(String),
    /// Creating a SUNDIALS object failed.
    Setup(String),
    /// A set-call refused its value (the call, its flag and SUNDIALS' message).
    Configure(String),
}

/// The integrator a flag came from: the column of [`FLAGS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Column {
    CvodeBdf = 0,
    IdaBdf = 1,
    ArkodeEsdirk = 2,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Class {
    Work,
    Accuracy,
    ErrorTest,
    Convergence,
    Linear,
    Evaluation,
    Input,
}

/// Each failure class with its flags in CVODE, IDA and ARKODE (a flag an integrator
/// lacks repeats one it has).
#[rustfmt::skip]
const FLAGS: [(Class, [c_int; 3]); 14] = {
    use Class::*;
    [
        (Work, [s::CV_TOO_MUCH_WORK, s::IDA_TOO_MUCH_WORK, ark::ARK_TOO_MUCH_WORK]),
        (Accuracy, [s::CV_TOO_MUCH_ACC, s::IDA_TOO_MUCH_ACC, ark::ARK_TOO_MUCH_ACC]),
        (ErrorTest, [s::CV_ERR_FAILURE, s::IDA_ERR_FAIL, ark::ARK_ERR_FAILURE]),
        (Convergence, [s::CV_CONV_FAILURE, s::IDA_CONV_FAIL, ark::ARK_CONV_FAILURE]),
        (Linear, [s::CV_LINIT_FAIL, s::IDA_LINIT_FAIL, ark::ARK_LINIT_FAIL]),
        (Linear, [s::CV_LSETUP_FAIL, s::IDA_LSETUP_FAIL, ark::ARK_LSETUP_FAIL]),
        (Linear, [s::CV_LSOLVE_FAIL, s::IDA_LSOLVE_FAIL, ark::ARK_LSOLVE_FAIL]),
        (Evaluation, [s::CV_RHSFUNC_FAIL, s::IDA_RES_FAIL, ark::ARK_RHSFUNC_FAIL]),
        (Evaluation, [s::CV_FIRST_RHSFUNC_ERR, s::IDA_FIRST_RES_FAIL, ark::ARK_FIRST_RHSFUNC_ERR]),
        (Evaluation, [s::CV_REPTD_RHSFUNC_ERR, s::IDA_REP_RES_ERR, ark::ARK_REPTD_RHSFUNC_ERR]),
        (Evaluation, [s::CV_UNREC_RHSFUNC_ERR, s::IDA_RES_FAIL, ark::ARK_UNREC_RHSFUNC_ERR]),
        (Input, [s::CV_ILL_INPUT, s::IDA_ILL_INPUT, ark::ARK_ILL_INPUT]),
        (Input, [s::CV_BAD_T, s::IDA_BAD_T, ark::ARK_BAD_T]),
        (Input, [s::CV_TOO_CLOSE, s::IDA_BAD_EWT, ark::ARK_TOO_CLOSE]),
    ]
};

/// What a negative return flag of the integrator in `column` means. A failure recorded
/// by a callback takes precedence: the flag then only says that SUNDIALS gave up
/// because of it.
pub(crate) fn classify<E: Clone>(
    column: Column,
    flag: c_int,
    outcome: &CallbackRecord<E>,
) -> RunFailure<E> {
    match &outcome.failure {
        Some(CallbackFailure::Panic(msg)) => return RunFailure::Panic(msg.clone()),
        Some(CallbackFailure::Error(e)) => return RunFailure::Callback(e.clone()),
        None => {}
    }
    let last_recoverable = outcome.recoverable.clone();
    let class = FLAGS
        .iter()
        .find(|(_, flags)| flags[column as usize] == flag)
        .map(|(class, _)| *class);
    match class {
        Some(Class::Work) => RunFailure::TooMuchWork,
        Some(Class::Accuracy) => RunFailure::TooMuchAccuracy,
        Some(Class::ErrorTest) => RunFailure::ErrorTest { last_recoverable },
        Some(Class::Convergence) => RunFailure::Convergence { last_recoverable },
        Some(Class::Linear) => RunFailure::LinearSolver { last_recoverable },
        Some(Class::Evaluation) => RunFailure::Evaluation {
            last_recoverable,
            flag,
        },
        Some(Class::Input) => RunFailure::Input { flag },
        None => RunFailure::Unknown { flag },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, PartialEq)]
    struct Oops;

    #[test]
    fn flags_map_to_their_class_in_each_column() {
        let none = CallbackRecord::<Oops>::default();
        for column in [Column::CvodeBdf, Column::IdaBdf, Column::ArkodeEsdirk] {
            let flag = FLAGS[0].1[column as usize];
            assert_eq!(classify(column, flag, &none), RunFailure::TooMuchWork);
            let flag = FLAGS[3].1[column as usize];
            assert!(matches!(
                classify(column, flag, &none),
                RunFailure::Convergence { .. }
            ));
        }
        assert_eq!(
            classify(Column::IdaBdf, -12345, &none),
            RunFailure::Unknown { flag: -12345 }
        );
        let panicked = CallbackRecord::<Oops> {
            failure: Some(CallbackFailure::Panic("boom".into())),
            recoverable: Some(Oops),
        };
        assert_eq!(
            classify(Column::CvodeBdf, s::CV_TOO_MUCH_WORK, &panicked),
            RunFailure::Panic("boom".into())
        );
    }
}
