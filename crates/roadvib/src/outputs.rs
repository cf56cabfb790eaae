//! What every JSON output of roadvib says about itself: its `kind` (which output it is), its
//! `schema_version` (bumped when a key changes meaning or disappears; new keys do not bump it)
//! and a `units` object naming the unit of each quantity key whose suffix could be misread
//! (`bending_stiffness_nm2` is N m², not nm²). The keys themselves stay as they are.

/// One kind of JSON output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutputKind {
    /// The `kind` value.
    pub name: &'static str,
    /// The `schema_version` value.
    pub schema_version: u32,
    /// `(key, unit)` of the quantity keys, for the `units` object.
    pub units: &'static [(&'static str, &'static str)],
}

/// `summary.json` of `roadvib run`.
pub const RUN_SUMMARY: OutputKind = OutputKind {
    name: "roadvib-run-summary",
    schema_version: 1,
    units: &[
        ("x_m", "m"),
        ("y_m", "m"),
        ("depth_m", "m"),
        ("ppv_m_s", "m/s"),
        ("ppv_vector_m_s", "m/s"),
        ("trrl_ppv_z_m_s", "m/s"),
        ("v_eff_max_m_s", "m/s"),
        ("v_eff_max_time_s", "s"),
        ("kb_f_max_m_s", "m/s"),
        ("energy_m2_s", "(m/s)^2 s"),
        ("speed_m_s", "m/s"),
        ("x_source_m", "m"),
        ("dt_s", "s"),
        ("tau_s", "s"),
        ("timings_s", "s"),
        ("first_band_nominal_hz", "Hz"),
        ("last_band_nominal_hz", "Hz"),
        ("averaging_time_s", "s"),
        ("level_reference_m_s", "m/s"),
        ("peak_dynamic_load_n", "N"),
        ("start_s", "s"),
        ("end_s", "s"),
        ("max_gap_m", "m"),
    ],
};

/// `axle_loads_summary.json` of `roadvib axle-loads`.
pub const AXLE_LOADS_SUMMARY: OutputKind = OutputKind {
    name: "roadvib-axle-loads-summary",
    schema_version: 1,
    units: &[
        ("speed_m_s", "m/s"),
        ("front_axle_y_at_t0_m", "m"),
        ("dt_s", "s"),
        ("initial_position_m", "m"),
        ("static_load_n", "N"),
        ("peak_dynamic_load_n", "N"),
        ("peak_time_s", "s"),
    ],
};

/// `site_summary.json` of `roadvib site transfer`.
pub const SITE_SUMMARY: OutputKind = OutputKind {
    name: "roadvib-site-summary",
    schema_version: 1,
    units: &[
        ("x_source_m", "m"),
        ("speed_m_s", "m/s"),
        ("ky_step_rad_m", "rad/m"),
        ("x_m", "m"),
        ("y_m", "m"),
        ("depth_m", "m"),
        ("compute_seconds", "s"),
    ],
};

/// `sweep.json` of `roadvib sweep`.
pub const SWEEP: OutputKind = OutputKind {
    name: "roadvib-sweep",
    schema_version: 1,
    units: &[
        ("image_distance_m", "m"),
        ("speed_m_s", "m/s"),
        ("dt_s", "s"),
        ("x_m", "m"),
        ("y_m", "m"),
        ("depth_m", "m"),
        ("ppv_m_s", "m/s"),
        ("ppv_vector_m_s", "m/s"),
        ("trrl_ppv_z_m_s", "m/s"),
        ("v_eff_max_m_s", "m/s"),
        ("v_eff_max_time_s", "s"),
        ("kb_f_max_m_s", "m/s"),
        ("energy_m2_s", "(m/s)^2 s"),
        ("peak_dynamic_load_n", "N"),
        ("start_s", "s"),
        ("end_s", "s"),
        ("max_gap_m", "m"),
        ("airborne_s", "s"),
        ("ppv_limit_m_s", "m/s"),
        ("site_s", "s"),
        ("timings_s", "s"),
    ],
};

/// `roadvib road section --json`.
pub const ROAD_SECTION: OutputKind = OutputKind {
    name: "roadvib-road-section",
    schema_version: 1,
    units: &[
        ("width_m", "m"),
        ("bending_stiffness_nm2", "N m^2"),
        ("mass_per_length_kg_m", "kg/m"),
        ("torsional_stiffness_nm2", "N m^2"),
        ("torsional_inertia_kgm", "kg m"),
        ("base_depth_m", "m"),
    ],
};

/// `roadvib vehicle modes --json`.
pub const VEHICLE_MODES: OutputKind = OutputKind {
    name: "roadvib-vehicle-modes",
    schema_version: 1,
    units: &[
        ("frequency_hz", "Hz"),
        ("shape", "mass-normalised: kg^-1/2"),
    ],
};

/// `summary.json` of `roadvib measure process`.
pub const MEASURE_SUMMARY: OutputKind = OutputKind {
    name: "roadvib-measure-summary",
    schema_version: 1,
    units: &[
        ("ppv_m_s", "m/s"),
        ("ppv_time_s", "s"),
        ("v_eff_max_m_s", "m/s"),
        ("kb_f_max_m_s", "m/s"),
        ("dominant_frequency_hz", "Hz"),
        ("input_sample_rate_hz", "Hz"),
        ("sample_rate_hz", "Hz"),
        ("start_time_s", "s"),
        ("x_m", "m"),
        ("y_m", "m"),
        ("depth_m", "m"),
        ("band_hz", "Hz"),
        ("ripple_db", "dB"),
        ("timings_s", "s"),
    ],
};

/// `compare.json` of `roadvib compare`.
pub const COMPARE_SUMMARY: OutputKind = OutputKind {
    name: "roadvib-compare-summary",
    schema_version: 1,
    units: &[
        ("x_m", "m"),
        ("y_m", "m"),
        ("depth_m", "m"),
        ("distance_m", "m"),
        ("ppv_measured_m_s", "m/s"),
        ("ppv_predicted_m_s", "m/s"),
        ("ppv_ratio", "predicted / measured"),
        ("band_hz", "Hz"),
        ("nominal_hz", "Hz"),
        ("difference_db", "dB, 10 log10(E_predicted / E_measured)"),
        ("geometric_mean_ratio", "predicted / measured"),
        ("spread_factor", "factor, exp(std ln r)"),
        ("share_within_factor_2", "fraction"),
        ("ripple_db", "dB"),
    ],
};

/// `identification.json` of `roadvib vehicle identify`.
pub const VEHICLE_IDENTIFICATION: OutputKind = OutputKind {
    name: "roadvib-vehicle-identification",
    schema_version: 1,
    units: &[
        ("sample_rate_hz", "Hz"),
        ("frequency_hz", "Hz"),
        ("frequency_std_hz", "Hz"),
        ("damping_ratio", "fraction of critical"),
        ("damping_std", "fraction of critical"),
        ("model_frequency_hz", "Hz"),
        ("identified_frequency_hz", "Hz"),
        ("identified_damping_ratio", "fraction of critical"),
        ("relative_frequency_error", "(identified - model) / model"),
        ("frequencies_hz", "Hz"),
        ("anpsd", "1 (each channel's PSD over its sum, averaged)"),
        ("f_min_hz", "Hz"),
        ("f_max_hz", "Hz"),
    ],
};

/// `assessment.json` of `roadvib run` (scenarios with `[assessment]`, a receiver grid or a
/// PPV limit).
pub const ASSESSMENT: OutputKind = OutputKind {
    name: "roadvib-assessment",
    schema_version: 1,
    units: &[
        ("x_m", "m"),
        ("y_m", "m"),
        ("depth_m", "m"),
        ("distance_m", "m"),
        ("value", "the result's unit"),
        ("limit", "the result's unit"),
    ],
};

/// The output of `roadvib assess --records FILE --json`.
pub const ASSESS_RECORDS: OutputKind = OutputKind {
    name: "roadvib-assess-records",
    schema_version: 1,
    units: &[
        ("value", "the result's unit"),
        ("limit", "the result's unit"),
    ],
};

/// `stochastic_summary.json` of `roadvib run` with `[computation] method = "stochastic"` or
/// `"monte-carlo"`.
pub const STOCHASTIC_SUMMARY: OutputKind = OutputKind {
    name: "roadvib-stochastic-summary",
    schema_version: 1,
    units: &[
        ("x_m", "m"),
        ("y_m", "m"),
        ("depth_m", "m"),
        ("rms_max_m_s", "m/s"),
        ("expected_peak_m_s", "m/s"),
        ("peak_std_m_s", "m/s"),
        ("third_octave_rms_m_s", "m/s"),
        ("centre_hz", "Hz"),
        ("ppv_quantiles_m_s", "m/s"),
        ("ppv_mean_std_error_m_s", "m/s"),
        ("speed_m_s", "m/s"),
        ("dt_s", "s"),
        ("timings_s", "s"),
    ],
};

/// `summary.json` of `roadvib soil invert` ([`crate::site_id::outputs::InversionSummary`]).
pub const SOIL_INVERSION_SUMMARY: OutputKind = OutputKind {
    name: "roadvib-soil-inversion-summary",
    schema_version: 1,
    units: &[("vs30_m_s", "m/s"), ("vs30_range_m_s", "m/s")],
};

/// `summary.json` of `roadvib soil scpt`.
pub const SOIL_SCPT_SUMMARY: OutputKind = OutputKind {
    name: "roadvib-soil-scpt-summary",
    schema_version: 1,
    units: &[
        ("vs30_m_s", "m/s"),
        ("vs_range_m_s", "m/s"),
        ("source_offset_m", "m"),
    ],
};

/// `summary.json` of `roadvib soil sasw`.
pub const SOIL_SASW_SUMMARY: OutputKind = OutputKind {
    name: "roadvib-soil-sasw-summary",
    schema_version: 1,
    units: &[("f_range_hz", "Hz")],
};

/// `summary.json` of `roadvib soil damping`.
pub const SOIL_DAMPING_SUMMARY: OutputKind = OutputKind {
    name: "roadvib-soil-damping-summary",
    schema_version: 1,
    units: &[("f_range_hz", "Hz")],
};

/// `soil_ensemble_summary.json` of `roadvib run` with `[soil] ensemble` or
/// `[soil.uncertainty]` ([`crate::prediction::SoilReceiverSummary`]).
pub const SOIL_ENSEMBLE_SUMMARY: OutputKind = OutputKind {
    name: "roadvib-soil-ensemble-summary",
    schema_version: 1,
    units: &[
        ("x_m", "m"),
        ("y_m", "m"),
        ("depth_m", "m"),
        ("ppv_quantiles_m_s", "m/s"),
        ("ppv_vector_quantiles_m_s", "m/s"),
        ("ppv_quantile_intervals_m_s", "m/s"),
        ("speed_m_s", "m/s"),
        ("dt_s", "s"),
        ("timings_s", "s"),
    ],
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Kinds are distinct, and no output names a key's unit twice.
    #[test]
    fn kinds_are_distinct_and_units_unique() {
        let all = [
            RUN_SUMMARY,
            AXLE_LOADS_SUMMARY,
            SITE_SUMMARY,
            SWEEP,
            ROAD_SECTION,
            VEHICLE_MODES,
            MEASURE_SUMMARY,
            COMPARE_SUMMARY,
            VEHICLE_IDENTIFICATION,
            ASSESSMENT,
            ASSESS_RECORDS,
            STOCHASTIC_SUMMARY,
            SOIL_INVERSION_SUMMARY,
            SOIL_SCPT_SUMMARY,
            SOIL_SASW_SUMMARY,
            SOIL_ENSEMBLE_SUMMARY,
            SOIL_DAMPING_SUMMARY,
        ];
        for (i, a) in all.iter().enumerate() {
            assert!(all[i + 1..].iter().all(|b| b.name != a.name));
            for (j, (key, _)) in a.units.iter().enumerate() {
                assert!(a.units[j + 1..].iter().all(|(k, _)| k != key), "{key}");
            }
        }
    }

    /// The kinds of the measurement commands are distinct from every other and name no
    /// key's unit twice.
    #[test]
    fn measurement_kinds_are_distinct_and_units_unique() {
        let others = [
            RUN_SUMMARY,
            AXLE_LOADS_SUMMARY,
            SITE_SUMMARY,
            SWEEP,
            ROAD_SECTION,
            VEHICLE_MODES,
        ];
        let ours = [MEASURE_SUMMARY, COMPARE_SUMMARY, VEHICLE_IDENTIFICATION];
        for (i, a) in ours.iter().enumerate() {
            assert!(others
                .iter()
                .chain(&ours[i + 1..])
                .all(|b| b.name != a.name));
            for (j, (key, _)) in a.units.iter().enumerate() {
                assert!(a.units[j + 1..].iter().all(|(k, _)| k != key), "{key}");
            }
        }
    }
}
