//! Statistical test harness (placeholder).
