//! The book documents what the code does: its trace column table
//! (`docs/src/formats/trace.md`) is the schema's, row for row.

use gangway_sim::output::trace::schema::markdown_table;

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

const FMU_PAGE: &str = include_str!("../docs/src/user/fmu.md");

/// The text of `page` between `<!-- NAME:begin -->` and `<!-- NAME:end -->`.
fn marked<'a>(page: &'a str, name: &str) -> &'a str {
    let begin = format!("<!-- {name}:begin -->\n");
    let end = format!("<!-- {name}:end -->");
    let start = page
        .find(&begin)
        .unwrap_or_else(|| panic!("the page has the {name} markers"))
        + begin.len();
    let stop = page[start..].find(&end).expect("end marker") + start;
    &page[start..stop]
}

#[test]
fn the_books_fmu_variable_tables_are_the_models() {
    use gangway_sim::fmi::{variables::markdown_table, ModelKind};
    for (name, kind) in [
        ("gangway-variables", ModelKind::Gangway),
        ("vessel-variables", ModelKind::Vessel),
    ] {
        let want = markdown_table(kind.variables());
        assert!(
            marked(FMU_PAGE, name) == want,
            "docs/src/user/fmu.md's {name} table is out of date; replace it with:\n{want}"
        );
    }
}
