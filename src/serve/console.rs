//! The console page, compiled in: HTML, script and style, with no network
//! access of their own (it works offline, behind any firewall).

pub const INDEX_HTML: &str = include_str!("../../assets/console/index.html");
pub const CONSOLE_JS: &str = include_str!("../../assets/console/console.js");
pub const CONSOLE_CSS: &str = include_str!("../../assets/console/console.css");
