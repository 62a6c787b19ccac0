//! The integration tests of `suspension-plot`, as one test binary: `render` draws charts
//! in memory and checks the SVG through the strict reader of `support`.

mod support;

mod render;
