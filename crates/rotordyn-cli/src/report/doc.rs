//! A report as a list of blocks, rendered to Markdown and to a standalone
//! HTML page (inline CSS; figures beside it under `figures/`, no network).
//!
//! The text of every block is Markdown (CommonMark inline syntax: `code`,
//! *emphasis*, **strong**, links). The HTML page keeps the blocks' own
//! structure (tables with their agree/differ row colours, figures with
//! captions) and renders each text with pulldown-cmark, so what reads as
//! Markdown in `report.md` shows formatted, never as literal backticks or
//! asterisks. Raw HTML in a text is shown as text, not passed through.

use pulldown_cmark::{Event, Options, Parser};

/// One block of the report.
#[derive(Clone, Debug)]
pub enum Block {
    /// Section heading (level 2).
    H2(String),
    /// Sub-section heading (level 3).
    H3(String),
    /// A paragraph (Markdown inline text).
    P(String),
    /// A bulleted list.
    List(Vec<String>),
    /// A table.
    Table {
        /// Column headers.
        headers: Vec<String>,
        /// Rows of cells.
        rows: Vec<Vec<String>>,
    },
    /// A figure: `stem` relative to the report folder, without extension
    /// (both `.svg` and `.png` exist), and a caption.
    Figure {
        /// Relative path stem.
        stem: String,
        /// Caption.
        caption: String,
    },
}

/// The whole report.
#[derive(Clone, Debug, Default)]
pub struct Doc {
    /// Title.
    pub title: String,
    /// Blocks in order.
    pub blocks: Vec<Block>,
}

impl Doc {
    /// Appends a block.
    pub fn push(&mut self, b: Block) {
        self.blocks.push(b);
    }

    /// Markdown rendering.
    pub fn to_markdown(&self) -> String {
        let mut s = format!("# {}\n\n", self.title);
        for b in &self.blocks {
            match b {
                Block::H2(t) => s.push_str(&format!("## {t}\n\n")),
                Block::H3(t) => s.push_str(&format!("### {t}\n\n")),
                Block::P(t) => s.push_str(&format!("{t}\n\n")),
                Block::List(items) => {
                    for i in items {
                        s.push_str(&format!("- {i}\n"));
                    }
                    s.push('\n');
                }
                Block::Table { headers, rows } => {
                    s.push_str(&format!("| {} |\n", headers.join(" | ")));
                    s.push_str(&format!("|{}\n", "---|".repeat(headers.len())));
                    for r in rows {
                        s.push_str(&format!(
                            "| {} |\n",
                            r.iter()
                                .map(|c| c.replace('|', "\\|"))
                                .collect::<Vec<_>>()
                                .join(" | ")
                        ));
                    }
                    s.push('\n');
                }
                Block::Figure { stem, caption } => s.push_str(&format!(
                    "![{caption}]({stem}.svg)\n\n*{caption}* ([PNG]({stem}.png))\n\n"
                )),
            }
        }
        s
    }

    /// Standalone HTML rendering.
    pub fn to_html(&self) -> String {
        let mut s = String::new();
        s.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n");
        s.push_str(&format!("<title>{}</title>\n", esc(&self.title)));
        s.push_str("<style>body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;max-width:1250px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{font-size:1.7em}h2{border-bottom:2px solid #ccc;padding-bottom:.2em;margin-top:2em}\
table{border-collapse:collapse;margin:1em 0;font-size:.9em}td,th{border:1px solid #bbb;padding:.3em .6em;text-align:left;vertical-align:top}\
th{background:#eef}figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:.9em;color:#444}\
.agree{background:#e6f6e6}.differ{background:#fbeaea}</style></head><body>\n");
        s.push_str(&format!("<h1>{}</h1>\n", esc(&self.title)));
        for b in &self.blocks {
            match b {
                Block::H2(t) => s.push_str(&format!("<h2>{}</h2>\n", inline(t))),
                Block::H3(t) => s.push_str(&format!("<h3>{}</h3>\n", inline(t))),
                Block::P(t) => s.push_str(&format!("<p>{}</p>\n", inline(t))),
                Block::List(items) => {
                    s.push_str("<ul>\n");
                    for i in items {
                        s.push_str(&format!("<li>{}</li>\n", inline(i)));
                    }
                    s.push_str("</ul>\n");
                }
                Block::Table { headers, rows } => {
                    s.push_str("<table><thead><tr>");
                    for h in headers {
                        s.push_str(&format!("<th>{}</th>", inline(h)));
                    }
                    s.push_str("</tr></thead><tbody>\n");
                    for r in rows {
                        let class = if r.iter().any(|c| c == "agree") {
                            " class=\"agree\""
                        } else if r.iter().any(|c| c == "differ") {
                            " class=\"differ\""
                        } else {
                            ""
                        };
                        s.push_str(&format!("<tr{class}>"));
                        for c in r {
                            s.push_str(&format!("<td>{}</td>", inline(c)));
                        }
                        s.push_str("</tr>\n");
                    }
                    s.push_str("</tbody></table>\n");
                }
                Block::Figure { stem, caption } => s.push_str(&format!(
                    "<figure><a href=\"{stem}.png\"><img src=\"{stem}.svg\" alt=\"{}\"></a><figcaption>{}</figcaption></figure>\n",
                    esc(&plain(caption)),
                    inline(caption)
                )),
            }
        }
        s.push_str("</body></html>\n");
        s
    }
}

fn esc(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The events of a Markdown text, raw HTML turned into text.
fn events(t: &str) -> impl Iterator<Item = Event<'_>> {
    Parser::new_ext(t, Options::ENABLE_STRIKETHROUGH).map(|e| match e {
        Event::Html(h) | Event::InlineHtml(h) => Event::Text(h),
        e => e,
    })
}

/// A Markdown text as inline HTML (CommonMark by pulldown-cmark, the
/// paragraph around a single-paragraph text left out).
fn inline(t: &str) -> String {
    let t = inline_only(t);
    let mut out = String::new();
    pulldown_cmark::html::push_html(&mut out, events(&t));
    let body = out.trim_end();
    match body
        .strip_prefix("<p>")
        .and_then(|b| b.strip_suffix("</p>"))
    {
        Some(inner) if !inner.contains("<p>") => inner.to_string(),
        _ => body.to_string(),
    }
}

/// The text with a leading block marker escaped, so that it reads as
/// inline content: a heading `1. The model` is not an ordered list, a cell
/// `- 3 dB` not a bullet, `# 5` not a heading, `> 2` not a quote.
fn inline_only(t: &str) -> String {
    let digits = t.bytes().take_while(u8::is_ascii_digit).count();
    let rest = &t[digits..];
    if digits > 0
        && (rest.starts_with(". ") || rest.starts_with(") ") || rest == "." || rest == ")")
    {
        return format!("{}\\{rest}", &t[..digits]);
    }
    if ["- ", "+ ", "* ", "#", ">"]
        .iter()
        .any(|m| t.starts_with(m))
        || t == "-"
    {
        return format!("\\{t}");
    }
    t.to_string()
}

/// A Markdown text as plain text (for attributes): its text and code spans.
fn plain(t: &str) -> String {
    let t = inline_only(t);
    events(&t)
        .filter_map(|e| match e {
            Event::Text(x) | Event::Code(x) => Some(x.to_string()),
            Event::SoftBreak | Event::HardBreak => Some(" ".into()),
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_markdown_is_rendered_and_raw_html_escaped() {
        assert_eq!(
            inline("`k_r` is *small*"),
            "<code>k_r</code> is <em>small</em>"
        );
        assert_eq!(inline("a <b>c</b> & d"), "a &lt;b&gt;c&lt;/b&gt; &amp; d");
        assert_eq!(inline("k_r and f_n"), "k_r and f_n");
        assert_eq!(plain("**x** = `1`"), "x = 1");
        assert_eq!(inline("1. The model"), "1. The model");
        assert_eq!(inline("- 3 dB"), "- 3 dB");
        assert_eq!(inline("3.1 Influence"), "3.1 Influence");
    }

    #[test]
    fn renders_tables_and_escapes() {
        let mut d = Doc {
            title: "T<1>".into(),
            ..Default::default()
        };
        d.push(Block::Table {
            headers: vec!["a".into(), "b".into()],
            rows: vec![vec!["x|y".into(), "agree".into()]],
        });
        d.push(Block::P("**bold** & more".into()));
        let md = d.to_markdown();
        assert!(md.contains("| x\\|y | agree |"));
        let html = d.to_html();
        assert!(html.contains("<title>T&lt;1&gt;</title>"));
        assert!(html.contains("<tr class=\"agree\">"));
        assert!(html.contains("<strong>bold</strong> &amp; more"), "{html}");
    }
}
