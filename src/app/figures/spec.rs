//! The paper's Figures 3-13 as data: the runs each needs (a case of `cases/paper/` and overrides),
//! and per panel which channel of which run is drawn in which of the paper's line styles.

/// The paper's line styles: each a dash pattern and (its discriminant) a palette index,
/// so that colour and dash agree in a figure.
pub(crate) use drumline::plot::Dash as Style;

/// One run: a case file of the paper's directory with overrides.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RunSpec {
    /// Unique name (the run's directory under `DIR/runs/`).
    pub name: &'static str,
    /// File stem in the cases directory.
    pub case: &'static str,
    /// `--set` overrides of the case file.
    pub set: &'static [&'static str],
}

/// One line of a panel: a `probes.csv` channel of a run.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LineSpec {
    /// The run's name ([`RunSpec::name`]).
    pub run: &'static str,
    /// `u@0.5`, `v@1.0`, ...
    pub channel: &'static str,
    /// The legend's label.
    pub label: &'static str,
    /// The paper's line style.
    pub style: Style,
}

/// One panel of a figure.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PanelSpec {
    /// The axis quantity, e.g. `(a) v(l/2, t)` (the unit is metres).
    pub quantity: &'static str,
    /// Its lines.
    pub lines: &'static [LineSpec],
}

/// One of the paper's figures.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FigureSpec {
    /// `fig03` ... `fig13`: the output file stem.
    pub id: &'static str,
    /// The figure's title.
    pub title: &'static str,
    /// The paper's caption, shortened.
    pub caption: &'static str,
    /// Its panels, top to bottom.
    pub panels: &'static [PanelSpec],
}

impl FigureSpec {
    /// The runs this figure draws, in first-use order.
    pub(crate) fn runs(&self) -> Vec<&'static str> {
        let mut out: Vec<&'static str> = Vec::new();
        for p in self.panels {
            for l in p.lines {
                if !out.contains(&l.run) {
                    out.push(l.run);
                }
            }
        }
        out
    }
}

const fn line(
    run: &'static str,
    channel: &'static str,
    label: &'static str,
    style: Style,
) -> LineSpec {
    LineSpec {
        run,
        channel,
        label,
        style,
    }
}

const fn run(name: &'static str, case: &'static str, set: &'static [&'static str]) -> RunSpec {
    RunSpec { name, case, set }
}

use Style::*;

/// Every run of every figure.
pub(crate) const RUNS: &[RunSpec] = &[
    run("fig03_n4", "fig03_convergence", &["model.elements=4"]),
    run("fig03_n8", "fig03_convergence", &["model.elements=8"]),
    run("fig03_n16", "fig03_convergence", &[]),
    run("fig03_n32", "fig03_convergence", &["model.elements=32"]),
    run("fig04_1d", "fig04_1d", &[]),
    run("fig04_2d_tc", "fig04_2d_tension_consistent", &[]),
    run("fig04_2d_u0", "fig04_2d_u0", &[]),
    run("fig05_1d", "fig05_1d", &[]),
    run("fig05_2d_tc", "fig05_2d_tension_consistent", &[]),
    run("fig05_2d_u0", "fig05_2d_u0", &[]),
    run("fig06_out_nl_c", "fig06_payout_nonlinear_constant", &[]),
    run("fig06_out_nl_g", "fig06_payout_nonlinear_gravity", &[]),
    run("fig06_out_lin_g", "fig06_payout_linear_gravity", &[]),
    run("fig06_in_nl_c", "fig06_retract_nonlinear_constant", &[]),
    run("fig06_in_nl_g", "fig06_retract_nonlinear_gravity", &[]),
    run("fig06_in_lin_g", "fig06_retract_linear_gravity", &[]),
    run("fig07", "fig07_pendulum", &[]),
    run("fig08", "fig08_guided", &[]),
    run("fig09_out", "fig09_payout", &[]),
    run("fig09_in", "fig09_retract", &[]),
    run("fig10_current", "fig10_current_z", &[]),
    run("fig10_still", "fig10_still", &[]),
    run("fig11_out", "fig11_payout", &[]),
    run("fig11_in", "fig11_retract", &[]),
    run("fig12_out", "fig12_payout", &[]),
    run("fig12_in", "fig12_retract", &[]),
    run("fig13_lin", "fig13_linear", &["solver.t_end=4"]),
    run("fig13_nl", "fig13_nonlinear", &["solver.t_end=4"]),
    run("fig13_water", "fig13_underwater", &["solver.t_end=4"]),
    // omega = 2 x the discrete model's first frequency at the mean length l0 + v1/omega
    // (10.0592 Hz, `drumline modes --set cable.length=0.503931`), REPRODUCTION.md.
    run(
        "fig13_lin_tuned",
        "fig13_linear",
        &["solver.t_end=4", "motion.omega_ratio=1.98752"],
    ),
];

const TC: &str = "2-D, u0 tension-cons.";
const U0: &str = "2-D, u0 = 0";

/// Figures 3-13.
pub(crate) const FIGURES: &[FigureSpec] = &[
    FigureSpec {
        id: "fig03",
        title: "Fig. 3: simply supported cable, midpoint, element convergence",
        caption: "1-D, b = 0.01 l0, n = 32, 16, 8, 4",
        panels: &[PanelSpec {
            quantity: "v(l/2, t)",
            lines: &[
                line("fig03_n32", "v@0.5", "n = 32", Solid),
                line("fig03_n16", "v@0.5", "n = 16", Dashed),
                line("fig03_n8", "v@0.5", "n = 8", DashDot),
                line("fig03_n4", "v@0.5", "n = 4", Dotted),
            ],
        }],
    },
    FigureSpec {
        id: "fig04",
        title: "Fig. 4: constant length, b = 0.005 m",
        caption: "v(x,0) = b sin(pi x/l0); tension-cons. u0 = -(pi b^2/8 l0) sin(2 pi x/l0)",
        panels: &[
            PanelSpec {
                quantity: "(a) v(l/2, t)",
                lines: &[
                    line("fig04_2d_tc", "v@0.5", TC, Solid),
                    line("fig04_2d_u0", "v@0.5", U0, Dashed),
                    line("fig04_1d", "v@0.5", "1-D", Dotted),
                ],
            },
            PanelSpec {
                quantity: "(b) u, tension-cons. u0",
                lines: &[
                    line("fig04_2d_tc", "u@0.25", "x = l0/4", Solid),
                    line("fig04_2d_tc", "u@0.75", "x = 3 l0/4", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(c) u(l/2, t)",
                lines: &[
                    line("fig04_2d_tc", "u@0.5", TC, Solid),
                    line("fig04_2d_u0", "u@0.5", U0, Dashed),
                ],
            },
            PanelSpec {
                quantity: "(d) u, u0 = 0",
                lines: &[
                    line("fig04_2d_u0", "u@0.25", "x = l0/4", Solid),
                    line("fig04_2d_u0", "u@0.75", "x = 3 l0/4", Dashed),
                ],
            },
        ],
    },
    FigureSpec {
        id: "fig05",
        title: "Fig. 5: constant length, b = 0.05 m",
        caption: "v(x,0) = b sin(pi x/l0); tension-cons. u0 = -(pi b^2/8 l0) sin(2 pi x/l0)",
        panels: &[
            PanelSpec {
                quantity: "(a) v(l/2, t)",
                lines: &[
                    line("fig05_2d_tc", "v@0.5", TC, Solid),
                    line("fig05_2d_u0", "v@0.5", U0, Dashed),
                    line("fig05_1d", "v@0.5", "1-D", Dotted),
                ],
            },
            PanelSpec {
                quantity: "(b) u, tension-cons. u0",
                lines: &[
                    line("fig05_2d_tc", "u@0.5", "x = l0/2", Solid),
                    line("fig05_2d_tc", "u@0.25", "x = l0/4", Dashed),
                    line("fig05_2d_tc", "u@0.75", "x = 3 l0/4", DashDot),
                ],
            },
            PanelSpec {
                quantity: "(c) u(l/2, t)",
                lines: &[
                    line("fig05_2d_tc", "u@0.5", TC, Solid),
                    line("fig05_2d_u0", "u@0.5", U0, Dashed),
                ],
            },
            PanelSpec {
                quantity: "(d) u, u0 = 0",
                lines: &[
                    line("fig05_2d_u0", "u@0.5", "x = l0/2", Solid),
                    line("fig05_2d_u0", "u@0.25", "x = l0/4", Dashed),
                    line("fig05_2d_u0", "u@0.75", "x = 3 l0/4", DashDot),
                ],
            },
        ],
    },
    FigureSpec {
        id: "fig06",
        title: "Fig. 6: fixed ends, constant-speed axial motion, midpoint",
        caption: "(a), (b) pay-out v0 = 1 m/s; (c), (d) retraction v0 = -1 m/s",
        panels: &[
            PanelSpec {
                quantity: "(a) u(l/2, t), v0 = 1 m/s",
                lines: &[
                    line("fig06_out_nl_c", "u@0.5", "non-lin., H = 100 N", Solid),
                    line("fig06_out_nl_g", "u@0.5", "non-lin., gravity H", Dotted),
                    line("fig06_out_lin_g", "u@0.5", "linear, gravity H", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(b) v(l/2, t), v0 = 1 m/s",
                lines: &[
                    line("fig06_out_nl_c", "v@0.5", "non-lin., H = 100 N", Solid),
                    line("fig06_out_nl_g", "v@0.5", "non-lin., gravity H", Dotted),
                    line("fig06_out_lin_g", "v@0.5", "linear, gravity H", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(c) u(l/2, t), v0 = -1 m/s",
                lines: &[
                    line("fig06_in_nl_c", "u@0.5", "non-lin., H = 100 N", Solid),
                    line("fig06_in_nl_g", "u@0.5", "non-lin., gravity H", Dotted),
                    line("fig06_in_lin_g", "u@0.5", "linear, gravity H", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(d) v(l/2, t), v0 = -1 m/s",
                lines: &[
                    line("fig06_in_nl_c", "v@0.5", "non-lin., H = 100 N", Solid),
                    line("fig06_in_nl_g", "v@0.5", "non-lin., gravity H", Dotted),
                    line("fig06_in_lin_g", "v@0.5", "linear, gravity H", Dashed),
                ],
            },
        ],
    },
    FigureSpec {
        id: "fig07",
        title: "Fig. 7: flexible pendulum (fixed-free), constant length",
        caption: "v(x,0) = b x/l0; free end and midpoint",
        panels: &[
            PanelSpec {
                quantity: "(a) u",
                lines: &[
                    line("fig07", "u@1.0", "free end", Solid),
                    line("fig07", "u@0.5", "midpoint", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(b) v",
                lines: &[
                    line("fig07", "v@1.0", "free end", Solid),
                    line("fig07", "v@0.5", "midpoint", Dashed),
                ],
            },
        ],
    },
    FigureSpec {
        id: "fig08",
        title: "Fig. 8: guided end mass (two fixed ends with a weight)",
        caption: "v(x,0) = b sin(pi x/l0); lower end and midpoint",
        panels: &[
            PanelSpec {
                quantity: "(a) u",
                lines: &[
                    line("fig08", "u@1.0", "lower end", Solid),
                    line("fig08", "u@0.5", "midpoint", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(b) v",
                lines: &[
                    line("fig08", "v@1.0", "lower end", Solid),
                    line("fig08", "v@0.5", "midpoint", Dashed),
                ],
            },
        ],
    },
    FigureSpec {
        id: "fig09",
        title: "Fig. 9: flexible pendulum with time-varying length",
        caption: "(a), (c) x' = 1 m/s; (b), (d) x' = -1 m/s; free end and midpoint",
        panels: &[
            PanelSpec {
                quantity: "(a) u, x' = 1 m/s",
                lines: &[
                    line("fig09_out", "u@1.0", "free end", Solid),
                    line("fig09_out", "u@0.5", "midpoint", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(b) u, x' = -1 m/s",
                lines: &[
                    line("fig09_in", "u@1.0", "free end", Solid),
                    line("fig09_in", "u@0.5", "midpoint", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(c) v, x' = 1 m/s",
                lines: &[
                    line("fig09_out", "v@1.0", "free end", Solid),
                    line("fig09_out", "v@0.5", "midpoint", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(d) v, x' = -1 m/s",
                lines: &[
                    line("fig09_in", "v@1.0", "free end", Solid),
                    line("fig09_in", "v@0.5", "midpoint", Dashed),
                ],
            },
        ],
    },
    FigureSpec {
        id: "fig10",
        title: "Fig. 10: 3-D underwater cable, b = 0.1 l0, midpoint",
        caption: "current 0.5 m/s along z against still water",
        panels: &[
            PanelSpec {
                quantity: "(a) u(l/2, t)",
                lines: &[
                    line("fig10_current", "u@0.5", "current 0.5 m/s (z)", Solid),
                    line("fig10_still", "u@0.5", "still water", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(b) v(l/2, t)",
                lines: &[
                    line("fig10_current", "v@0.5", "current 0.5 m/s (z)", Solid),
                    line("fig10_still", "v@0.5", "still water", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(c) w(l/2, t)",
                lines: &[
                    line("fig10_current", "w@0.5", "current 0.5 m/s (z)", Solid),
                    line("fig10_still", "w@0.5", "still water", Dashed),
                ],
            },
        ],
    },
    FigureSpec {
        id: "fig11",
        title: "Fig. 11: underwater (still water), time-dependent length, midpoint",
        caption: "2-D, u(x,0) = 0, v(x,0) = b sin(pi x/l0)",
        panels: &[
            PanelSpec {
                quantity: "(a) u(l/2, t)",
                lines: &[
                    line("fig11_out", "u@0.5", "v0 = 1 m/s", Solid),
                    line("fig11_in", "u@0.5", "v0 = -1 m/s", Dashed),
                ],
            },
            PanelSpec {
                quantity: "(b) v(l/2, t)",
                lines: &[
                    line("fig11_out", "v@0.5", "v0 = 1 m/s", Solid),
                    line("fig11_in", "v@0.5", "v0 = -1 m/s", Dashed),
                ],
            },
        ],
    },
    FigureSpec {
        id: "fig12",
        title: "Fig. 12: underwater, current 0.5 m/s along y, midpoint",
        caption: "2-D, starting at rest undeflected",
        panels: &[
            PanelSpec {
                quantity: "(a) u(l/2, t)",
                lines: &[
                    line("fig12_out", "u@0.5", "v0 = 1 m/s", Solid),
                    line("fig12_in", "u@0.5", "v0 = -1 m/s", DashDot),
                ],
            },
            PanelSpec {
                quantity: "(b) v(l/2, t)",
                lines: &[
                    line("fig12_out", "v@0.5", "v0 = 1 m/s", Solid),
                    line("fig12_in", "v@0.5", "v0 = -1 m/s", DashDot),
                ],
            },
        ],
    },
    FigureSpec {
        id: "fig13",
        title: "Fig. 13: sinusoidal axial motion x' = 0.5 sin(omega t), omega = 2 Omega",
        caption: "1-D, midpoint, 4 s; (b) linear with omega = 2 x the discrete frequency at the mean length",
        panels: &[
            PanelSpec {
                quantity: "(a) v(l/2, t)",
                lines: &[
                    line("fig13_water", "v@0.5", "underwater", Solid),
                    line("fig13_nl", "v@0.5", "non-linear", Dashed),
                    line("fig13_lin", "v@0.5", "linear", Dotted),
                ],
            },
            PanelSpec {
                quantity: "(b) v(l/2, t), retuned",
                lines: &[
                    line("fig13_lin", "v@0.5", "linear", Dotted),
                    line("fig13_lin_tuned", "v@0.5", "linear, retuned", DashDot),
                ],
            },
        ],
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_line_names_a_run_and_runs_are_unique() {
        for f in FIGURES {
            for r in f.runs() {
                assert!(RUNS.iter().any(|s| s.name == r), "{}: {r}", f.id);
            }
        }
        for (i, a) in RUNS.iter().enumerate() {
            assert!(RUNS[i + 1..].iter().all(|b| b.name != a.name), "{}", a.name);
        }
        let ids: Vec<&str> = FIGURES.iter().map(|f| f.id).collect();
        let expected: Vec<String> = (3..=13).map(|k| format!("fig{k:02}")).collect();
        assert_eq!(ids, expected);
    }
}
