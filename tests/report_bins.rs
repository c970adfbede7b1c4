//! The HTML tables' number format: integer digits grouped by thousands, other text unchanged.

use airlube::report::bins_section::group_thousands;

#[test]
fn thousands_separators() {
    for (cell, want) in [
        ("1214048", "1,214,048"),
        ("-657707", "-657,707"),
        ("1740", "1,740"),
        ("5350.5", "5,350.5"),
        ("100.0", "100.0"),
        ("999", "999"),
        ("0.1323", "0.1323"),
        ("-0.5", "-0.5"),
        ("12345678901", "12,345,678,901"),
        ("laden", "laden"),
        ("1e5", "1e5"),
        ("12.5.3", "12.5.3"),
        ("", ""),
        ("-", "-"),
        ("–", "–"),
        ("2026-12-16", "2026-12-16"),
    ] {
        assert_eq!(group_thousands(cell), want, "{cell:?}");
    }
}
