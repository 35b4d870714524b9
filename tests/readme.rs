//! The book documents what the code does: its trace column table
//! (`docs/src/formats/trace.md`) is the schema's, row for row.

use gangway_sim::trace::schema::markdown_table;

const PAGE: &str = include_str!("../docs/src/formats/trace.md");
const BEGIN: &str = "<!-- trace-columns:begin -->\n";
const END: &str = "<!-- trace-columns:end -->";

#[test]
fn the_books_column_table_is_the_schema() {
    let start = PAGE.find(BEGIN).expect("the trace page has the trace-columns markers") + BEGIN.len();
    let end = PAGE[start..].find(END).expect("end marker") + start;
    let documented = &PAGE[start..end];
    let want = markdown_table();
    assert!(
        documented == want,
        "docs/src/formats/trace.md's column table is out of date; replace it with:\n{want}"
    );
}
