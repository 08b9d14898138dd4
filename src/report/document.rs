//! A report as data — headings, paragraphs, lists, tables, images — written once as Markdown and once as a
//! self-contained `index.html`, so the two never say different things. `code` spans in text become `<code>`.

/// One block of a report.
#[derive(Debug, Clone)]
pub enum Block {
    /// A heading of level 1–3.
    Heading(u8, String),
    /// A paragraph.
    Paragraph(String),
    /// A bulleted list.
    List(Vec<String>),
    /// A table with a header row.
    Table(Vec<String>, Vec<Vec<String>>),
    /// Images side by side: (file name relative to the report, caption).
    Images(Vec<(String, String)>),
}

/// A report.
#[derive(Debug, Clone, Default)]
pub struct Document {
    /// The blocks in order; the first level-1 heading is the HTML title.
    pub blocks: Vec<Block>,
}

impl Document {
    /// Appends a heading.
    pub fn heading(&mut self, level: u8, text: impl Into<String>) {
        self.blocks.push(Block::Heading(level, text.into()));
    }

    /// Appends a paragraph.
    pub fn paragraph(&mut self, text: impl Into<String>) {
        self.blocks.push(Block::Paragraph(text.into()));
    }

    /// Appends a list.
    pub fn list(&mut self, items: Vec<String>) {
        self.blocks.push(Block::List(items));
    }

    /// Appends a table.
    pub fn table(&mut self, header: &[&str], rows: Vec<Vec<String>>) {
        self.blocks.push(Block::Table(header.iter().map(|h| h.to_string()).collect(), rows));
    }

    /// Appends a row of images.
    pub fn images(&mut self, images: Vec<(String, String)>) {
        self.blocks.push(Block::Images(images));
    }

    /// The report as Markdown.
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        for block in &self.blocks {
            match block {
                Block::Heading(level, text) => out += &format!("{} {text}\n\n", "#".repeat(usize::from(*level))),
                Block::Paragraph(text) => out += &format!("{text}\n\n"),
                Block::List(items) => {
                    items.iter().for_each(|i| out += &format!("- {i}\n"));
                    out += "\n";
                }
                Block::Table(header, rows) => {
                    let cell = |c: &String| c.replace('|', "\\|");
                    out += &format!("| {} |\n", header.iter().map(cell).collect::<Vec<_>>().join(" | "));
                    out += &format!("|{}\n", "---|".repeat(header.len()));
                    for row in rows {
                        out += &format!("| {} |\n", row.iter().map(cell).collect::<Vec<_>>().join(" | "));
                    }
                    out += "\n";
                }
                Block::Images(images) => {
                    let cells: Vec<String> = images.iter().map(|(f, c)| format!("![{c}]({f})")).collect();
                    out += &format!("{}\n\n", cells.join(" "));
                }
            }
        }
        out
    }

    /// The report as one HTML page.
    pub fn html(&self) -> String {
        let title = self
            .blocks
            .iter()
            .find_map(|b| match b {
                Block::Heading(1, t) => Some(escape(t)),
                _ => None,
            })
            .unwrap_or_default();
        let mut body = String::new();
        for block in &self.blocks {
            match block {
                Block::Heading(level, text) => body += &format!("<h{level}>{}</h{level}>\n", inline(text)),
                Block::Paragraph(text) => body += &format!("<p>{}</p>\n", inline(text)),
                Block::List(items) => {
                    body += "<ul>\n";
                    items.iter().for_each(|i| body += &format!("<li>{}</li>\n", inline(i)));
                    body += "</ul>\n";
                }
                Block::Table(header, rows) => {
                    body += "<table>\n<tr>";
                    header.iter().for_each(|h| body += &format!("<th>{}</th>", inline(h)));
                    body += "</tr>\n";
                    for row in rows {
                        body += "<tr>";
                        row.iter().for_each(|c| body += &format!("<td>{}</td>", inline(c)));
                        body += "</tr>\n";
                    }
                    body += "</table>\n";
                }
                Block::Images(images) => {
                    body += "<div class=\"images\">\n";
                    for (file, caption) in images {
                        let (f, c) = (escape(file), inline(caption));
                        body += &format!(
                            "<figure><a href=\"{f}\"><img src=\"{f}\" alt=\"{}\"></a><figcaption>{c}</figcaption></figure>\n",
                            escape(caption)
                        );
                    }
                    body += "</div>\n";
                }
            }
        }
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n<style>\n\
             body {{ font-family: sans-serif; max-width: 1200px; margin: 2em auto; padding: 0 1em; line-height: 1.45; }}\n\
             table {{ border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }}\n\
             th, td {{ border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }}\n\
             th {{ background: #f3f3f3; }}\n\
             .images {{ display: flex; flex-wrap: wrap; gap: 1em; }}\n\
             figure {{ margin: 0; }} img {{ max-width: 100%; image-rendering: pixelated; border: 1px solid #ddd; }}\n\
             figcaption {{ font-size: 0.85em; color: #444; }}\n\
             code {{ background: #f3f3f3; padding: 0 0.2em; }}\n</style>\n</head>\n<body>\n{body}</body>\n</html>\n"
        )
    }
}

/// `&`, `<`, `>` and `"` escaped.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Escaped text with `code` spans and **bold** runs (bold is not looked for inside code).
fn inline(text: &str) -> String {
    let alternate = |text: &str, mark: &str, tag: &str, inner: &dyn Fn(&str) -> String| -> String {
        text.split(mark)
            .enumerate()
            .map(|(i, part)| if i % 2 == 1 { format!("<{tag}>{}</{tag}>", inner(part)) } else { inner(part) })
            .collect()
    };
    let bold = |part: &str| alternate(part, "**", "strong", &|p: &str| p.to_string());
    escape(text)
        .split('`')
        .enumerate()
        .map(|(i, part)| if i % 2 == 1 { format!("<code>{part}</code>") } else { bold(part) })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markdown_and_html_carry_the_same_content_escaped() {
        let mut d = Document::default();
        d.heading(1, "Report <1>");
        d.paragraph("uses `x < y` & **more** `a**b`");
        d.table(&["a", "b|c"], vec![vec!["1".into(), "<2>".into()]]);
        d.images(vec![("a.png".into(), "first \"one\"".into())]);
        let md = d.markdown();
        assert!(
            md.starts_with("# Report <1>\n") && md.contains("| a | b\\|c |") && md.contains("![first \"one\"](a.png)")
        );
        let html = d.html();
        assert!(html.contains("<title>Report &lt;1&gt;</title>"));
        assert!(html.contains("uses <code>x &lt; y</code> &amp; <strong>more</strong> <code>a**b</code>"));
        assert!(html.contains("<td>&lt;2&gt;</td>") && html.contains("alt=\"first &quot;one&quot;\""));
        assert!(!html.contains("<2>"));
    }
}
