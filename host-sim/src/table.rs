//! A small numeric table rendered three ways from the same cells: aligned text for the
//! terminal, CSV (full precision, for scripts) and Markdown (for reports). `bench` builds
//! its Table-5 table once and prints or writes it in every form.

use std::fmt::Write as _;

/// How a column's numbers are shown in text and Markdown (CSV always has full precision).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Fixed decimals.
    Fixed(usize),
    /// A share in 0..1 shown as a whole percentage (`37%`).
    Percent,
}

/// One column: its CSV key, its text/Markdown title and its format.
#[derive(Clone, Debug)]
pub struct Column {
    /// CSV header (snake case).
    pub key: String,
    /// Text and Markdown header.
    pub title: String,
    /// Number format for text and Markdown.
    pub format: Format,
}

impl Column {
    /// A column.
    pub fn new(key: &str, title: &str, format: Format) -> Column {
        Column {
            key: key.to_string(),
            title: title.to_string(),
            format,
        }
    }
}

/// A table: a label column, then numeric columns; a missing cell (`None`) shows as `-`
/// in text and Markdown and is empty in CSV.
#[derive(Clone, Debug)]
pub struct Table {
    /// CSV key and title of the label column.
    pub label: (String, String),
    /// The numeric columns.
    pub columns: Vec<Column>,
    /// Rows: label and one cell per column.
    pub rows: Vec<(String, Vec<Option<f64>>)>,
}

impl Table {
    /// An empty table with the label column `key` / `title`.
    pub fn new(key: &str, title: &str, columns: Vec<Column>) -> Table {
        Table {
            label: (key.to_string(), title.to_string()),
            columns,
            rows: Vec::new(),
        }
    }

    /// Adds a row (missing cells at the end are filled with `None`).
    pub fn push(&mut self, label: &str, mut cells: Vec<Option<f64>>) {
        cells.resize(self.columns.len(), None);
        self.rows.push((label.to_string(), cells));
    }

    fn shown(&self, col: &Column, cell: Option<f64>) -> String {
        match (cell, col.format) {
            (None, _) => "-".to_string(),
            (Some(x), Format::Fixed(d)) => format!("{x:.d$}"),
            (Some(x), Format::Percent) => format!("{:.0}%", x * 100.0),
        }
    }

    /// Shown cells, row by row (label first).
    fn shown_rows(&self) -> Vec<Vec<String>> {
        self.rows
            .iter()
            .map(|(label, cells)| {
                std::iter::once(label.clone())
                    .chain(
                        self.columns
                            .iter()
                            .zip(cells)
                            .map(|(c, &x)| self.shown(c, x)),
                    )
                    .collect()
            })
            .collect()
    }

    fn titles(&self) -> Vec<String> {
        std::iter::once(self.label.1.clone())
            .chain(self.columns.iter().map(|c| c.title.clone()))
            .collect()
    }

    /// Aligned text: the label column left-aligned, numbers right-aligned, one line per row.
    pub fn text(&self) -> String {
        let titles = self.titles();
        let rows = self.shown_rows();
        let widths: Vec<usize> = (0..titles.len())
            .map(|i| {
                rows.iter()
                    .filter_map(|r| r.get(i))
                    .chain(titles.get(i))
                    .map(|s| s.chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: &[String]| {
            let parts: Vec<String> = cells
                .iter()
                .zip(&widths)
                .enumerate()
                .map(|(i, (s, &w))| {
                    if i == 0 {
                        format!("{s:<w$}")
                    } else {
                        format!("{s:>w$}")
                    }
                })
                .collect();
            parts.join("  ").trim_end().to_string()
        };
        let mut out = String::new();
        let _ = writeln!(out, "{}", line(&titles));
        for r in &rows {
            let _ = writeln!(out, "{}", line(r));
        }
        out
    }

    /// CSV (RFC 4180): a header of keys, numbers in full (round-trip) precision, shares as
    /// 0..1, empty cells where a value does not apply.
    pub fn csv(&self) -> String {
        let mut out = String::new();
        let header: Vec<String> = std::iter::once(&self.label.0)
            .chain(self.columns.iter().map(|c| &c.key))
            .map(|s| csv_field(s))
            .collect();
        let _ = writeln!(out, "{}", header.join(","));
        for (label, cells) in &self.rows {
            let fields: Vec<String> = std::iter::once(csv_field(label))
                .chain(
                    cells
                        .iter()
                        .map(|x| x.map_or(String::new(), |v| v.to_string())),
                )
                .collect();
            let _ = writeln!(out, "{}", fields.join(","));
        }
        out
    }

    /// A GitHub-flavoured Markdown table (numbers right-aligned).
    pub fn markdown(&self) -> String {
        let titles = self.titles();
        let mut out = String::new();
        let md = |cells: &[String]| {
            let escaped: Vec<String> = cells.iter().map(|s| s.replace('|', "\\|")).collect();
            format!("| {} |", escaped.join(" | "))
        };
        let _ = writeln!(out, "{}", md(&titles));
        let rule: Vec<&str> = (0..titles.len())
            .map(|i| if i == 0 { ":--" } else { "--:" })
            .collect();
        let _ = writeln!(out, "|{}|", rule.join("|"));
        for r in self.shown_rows() {
            let _ = writeln!(out, "{}", md(&r));
        }
        out
    }
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        let mut t = Table::new(
            "algorithm",
            "algorithm",
            vec![
                Column::new("mean", "mean", Format::Fixed(2)),
                Column::new("optimal_share", "optimal", Format::Percent),
            ],
        );
        t.push("improved", vec![Some(1.0 / 3.0), Some(0.25)]);
        t.push("optimum", vec![Some(2.0)]);
        t
    }

    #[test]
    fn text_is_aligned() {
        assert_eq!(
            sample().text(),
            "algorithm  mean  optimal\nimproved   0.33      25%\noptimum    2.00        -\n"
        );
    }

    #[test]
    fn csv_has_full_precision_and_empty_missing_cells() {
        assert_eq!(
            sample().csv(),
            "algorithm,mean,optimal_share\nimproved,0.3333333333333333,0.25\noptimum,2,\n"
        );
    }

    #[test]
    fn markdown_is_a_gfm_table() {
        assert_eq!(
            sample().markdown(),
            "| algorithm | mean | optimal |\n|:--|--:|--:|\n| improved | 0.33 | 25% |\n| optimum | 2.00 | - |\n"
        );
    }

    #[test]
    fn csv_quotes_fields_that_need_it() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
    }
}
