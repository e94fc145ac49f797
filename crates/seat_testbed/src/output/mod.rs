//! The views of a report: human tables, JSON, and the CSV files behind the figures.

pub mod csv;
pub mod json;
pub mod table;
