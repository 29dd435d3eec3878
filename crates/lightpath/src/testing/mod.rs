//! Statistical test harness: χ² goodness-of-fit tests of sampling routines against their
//! claimed densities (after Mitsuba 3's `chi2.py` and pbrt's `bsdfs_test`), and the special
//! functions they need.
//!
//! Compiled for the crate's own tests and, with the `testing` feature, for other crates' and
//! integration tests:
//!
//! ```ignore
//! use lightpath::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
//! use lightpath::testing::Chi2Test;
//!
//! const FAMILY: usize = 7; // χ² tests in this file, for the Šidák correction
//!
//! #[test]
//! fn cosine_hemisphere() {
//!     Chi2Test::spherical("cosine_hemisphere")
//!         .test_count(FAMILY)
//!         .run(|u| Some(sample_cosine_hemisphere(u)), |w| cosine_hemisphere_pdf(w.z))
//!         .assert_passed();
//! }
//! ```

pub mod chi2;
pub mod domain;
pub mod gamma;

pub use chi2::{assert_chi2, chi2_discrete, seed_from_name, sidak_alpha, Chi2Result, Chi2Test};
pub use domain::{Domain, DomainPoint};
pub use gamma::{chi2_cdf, chi2_sf, ln_gamma, regularized_gamma_p, regularized_gamma_q};
