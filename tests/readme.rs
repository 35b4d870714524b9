//! The README documents what the code does: its trace column table is the
//! schema's, row for row.

use gangway_sim::trace::schema::markdown_table;

const README: &str = include_str!("../README.md");
const BEGIN: &str = "<!-- trace-columns:begin -->\n";
const END: &str = "<!-- trace-columns:end -->";

#[test]
fn the_readme_column_table_is_the_schema() {
    let start = README.find(BEGIN).expect("README has the trace-columns markers") + BEGIN.len();
    let end = README[start..].find(END).expect("end marker") + start;
    let documented = &README[start..end];
    let want = markdown_table();
    assert!(
        documented == want,
        "README.md's trace column table is out of date; replace it with:\n{want}"
    );
}
