//! `--ascii`: the last drawing pass replaces every non-ASCII cell of the screen by an ASCII
//! look-alike (box drawing by `+ - |`, braille dots by `.`, bullets by `*`, Greek letters by
//! their Latin initials), so what reaches the terminal is pure ASCII whatever a widget drew.

use ratatui::buffer::Buffer;

/// The ASCII stand-in for one drawn symbol (a symbol is ASCII already, or one character).
pub fn ascii_symbol(symbol: &str) -> &'static str {
    let Some(c) = symbol.chars().next() else {
        return " ";
    };
    match c {
        // Box drawing: horizontals, verticals, everything else (corners, tees, crosses).
        '─' | '━' | '═' | '╌' | '┄' | '┈' | '╴' | '╶' | '╸' | '╺' => "-",
        '│' | '┃' | '║' | '╎' | '┆' | '┊' | '╵' | '╷' | '╹' | '╻' => "|",
        '\u{2500}'..='\u{257F}' => "+",
        // Braille: blank stays blank, any dot is a dot.
        '\u{2800}' => " ",
        '\u{2801}'..='\u{28FF}' => ".",
        // Block elements and shades (bars, half blocks) are filled cells.
        '\u{2580}'..='\u{259F}' => "#",
        '•' | '●' | '◆' | '■' | '○' | '◦' | '∙' => "*",
        '·' => ".",
        '…' => ".",
        '±' => "+",
        '×' => "x",
        '°' => "o",
        '−' | '–' | '—' => "-",
        '▲' | '△' => "^",
        '▼' | '▽' => "v",
        '◀' | '←' => "<",
        '▶' | '→' => ">",
        'ζ' => "z",
        'ω' => "w",
        'θ' => "t",
        'λ' => "l",
        'ψ' => "p",
        'μ' => "u",
        'ε' => "e",
        'Δ' | 'δ' => "d",
        'ξ' => "x",
        'ρ' => "r",
        'σ' => "s",
        'τ' => "t",
        'φ' => "f",
        _ => "?",
    }
}

/// Replace every non-ASCII symbol of `buf` by [`ascii_symbol`].
pub fn to_ascii(buf: &mut Buffer) {
    for cell in buf.content.iter_mut() {
        if !cell.symbol().is_ascii() {
            let s = ascii_symbol(cell.symbol());
            cell.set_symbol(s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_mapped_symbol_is_ascii() {
        // The box-drawing, braille and block ranges, and the listed specials.
        let ranges = [
            ('\u{2500}', '\u{259F}'),
            ('\u{2800}', '\u{28FF}'),
            ('\u{0391}', '\u{03C9}'),
        ];
        for (a, b) in ranges {
            for c in a..=b {
                let s = c.to_string();
                assert!(ascii_symbol(&s).is_ascii(), "{c:?}");
            }
        }
        for c in "•·…±×°−–—▲▼◀▶ζωθλψμ".chars() {
            assert!(ascii_symbol(&c.to_string()).is_ascii(), "{c:?}");
        }
    }
}
