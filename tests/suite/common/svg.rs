//! Just enough SVG reading for the figure tests: the texts, polylines and rectangles that
//! plotters writes (one element per line, attributes in double quotes).

/// The value of attribute `name` in one element's text.
pub fn attr<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = element.find(&key)? + key.len();
    element[start..].find('"').map(|end| &element[start..start + end])
}

fn number(element: &str, name: &str) -> f64 {
    attr(element, name).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN)
}

/// The document's width and height, in px.
pub fn size(svg: &str) -> (f64, f64) {
    (number(svg, "width"), number(svg, "height"))
}

/// Every text element's content, unescaped and trimmed.
pub fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>').and_then(|(_, rest)| rest.split_once("</text>")))
        .map(|(content, _)| {
            content
                .trim()
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&quot;", "\"")
                .replace("&apos;", "'")
                .replace("&amp;", "&")
        })
        .collect()
}

/// Every polyline: its stroke colour and its points.
pub fn polylines(svg: &str) -> Vec<(String, Vec<(f64, f64)>)> {
    svg.lines()
        .filter(|l| l.trim_start().starts_with("<polyline"))
        .map(|l| {
            let points = attr(l, "points")
                .unwrap_or("")
                .split_whitespace()
                .filter_map(|p| p.split_once(','))
                .map(|(x, y)| (x.parse().unwrap(), y.parse().unwrap()))
                .collect();
            (attr(l, "stroke").unwrap_or("").to_string(), points)
        })
        .collect()
}

/// Every unfilled rectangle (a frame, such as the legend's): `(x0, y0, x1, y1)`.
pub fn frames(svg: &str) -> Vec<(f64, f64, f64, f64)> {
    svg.lines()
        .filter(|l| l.trim_start().starts_with("<rect") && attr(l, "fill") == Some("none"))
        .map(|l| {
            let (x, y) = (number(l, "x"), number(l, "y"));
            (x, y, x + number(l, "width"), y + number(l, "height"))
        })
        .collect()
}
