//! Colours: the named ANSI colours only (they follow the user's terminal palette, over SSH
//! too) — the 16 where the terminal has them, the 8 base ones where it may not (`TERM=xterm`,
//! GNU screen's `screen`, the Linux console), where grey would be black on black and the
//! light colours are the base ones made bold — or none at all when `NO_COLOR` is set (or
//! `TERM=dumb`).

use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;

/// The charts' lines, for their markers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Line {
    Cabin,
    Vent,
    Ambient,
    Setpoint,
}

/// The colours a terminal offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Palette {
    /// None (`NO_COLOR`, `TERM=dumb`): markers and attributes only.
    None,
    /// The 8 base colours: no grey, no light colours.
    Eight,
    /// The 16 named colours (256-colour and true-colour terminals have them too).
    Sixteen,
}

impl Palette {
    /// From the environment's `NO_COLOR`, `COLORTERM` and `TERM`: a terminal that says it
    /// has 16, 256 or direct colours (`xterm-256color`, `screen-256color`, `*-16color`,
    /// `*-direct`, a `COLORTERM`) has the 16; a bare `xterm`, `screen`, `tmux`, `linux`,
    /// `vt100`… may have 8 only (their terminfo says 8), so 8 are used.
    pub fn detect(no_color: Option<&str>, term: Option<&str>, colorterm: Option<&str>) -> Palette {
        if no_color.is_some_and(|v| !v.is_empty()) {
            return Palette::None;
        }
        let term = term.unwrap_or("");
        if term == "dumb" {
            return Palette::None;
        }
        let rich = ["256color", "16color", "direct", "truecolor", "24bit"];
        if colorterm.is_some_and(|v| !v.is_empty()) || rich.iter().any(|r| term.contains(r)) {
            return Palette::Sixteen;
        }
        // Terminals whose own names carry no colour count and whose terminfo says 16+.
        let known16 = [
            "alacritty",
            "kitty",
            "wezterm",
            "foot",
            "contour",
            "ghostty",
            "iterm",
        ];
        if known16.iter().any(|k| term.starts_with(k)) {
            return Palette::Sixteen;
        }
        Palette::Eight
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Theme {
    pub palette: Palette,
}

impl Theme {
    /// No colour: what `NO_COLOR` gives (and the snapshots show).
    pub const PLAIN: Theme = Theme {
        palette: Palette::None,
    };

    pub fn from_env() -> Theme {
        let var = |k: &str| std::env::var(k).ok();
        Theme {
            palette: Palette::detect(
                var("NO_COLOR").as_deref(),
                var("TERM").as_deref(),
                var("COLORTERM").as_deref(),
            ),
        }
    }

    fn color(&self) -> bool {
        self.palette != Palette::None
    }

    fn fg(&self, c: Color) -> Style {
        if self.color() {
            Style::default().fg(c)
        } else {
            Style::default()
        }
    }

    /// A light colour, or with 8 colours its base colour in bold (which most such terminals
    /// show bright).
    fn light(&self, light: Color, base: Color) -> Style {
        match self.palette {
            Palette::None => Style::default(),
            Palette::Eight => Style::default().fg(base).add_modifier(Modifier::BOLD),
            Palette::Sixteen => Style::default().fg(light),
        }
    }

    pub fn cabin(&self) -> Style {
        self.fg(Color::Yellow)
    }
    pub fn vent(&self) -> Style {
        self.fg(Color::Cyan)
    }
    pub fn ambient(&self) -> Style {
        self.fg(Color::Red)
    }
    pub fn setpoint(&self) -> Style {
        self.fg(Color::Green)
    }
    /// A chart line's colour.
    pub fn line(&self, line: Line) -> Style {
        match line {
            Line::Cabin => self.cabin(),
            Line::Vent => self.vent(),
            Line::Ambient => self.ambient(),
            Line::Setpoint => self.setpoint(),
        }
    }
    /// Light magenta: the dark blue it was reads poorly on a black background.
    pub fn evap(&self) -> Style {
        self.light(Color::LightMagenta, Color::Magenta)
    }
    pub fn heats(&self) -> Style {
        self.light(Color::LightRed, Color::Red)
    }
    pub fn cools(&self) -> Style {
        self.light(Color::LightBlue, Color::Blue)
    }
    /// Secondary text: grey with 16 colours; with 8 there is no grey (bright black is black
    /// there, invisible on black), so the default colour, faint.
    pub fn dim(&self) -> Style {
        match self.palette {
            Palette::None => Style::default(),
            Palette::Eight => Style::default().add_modifier(Modifier::DIM),
            Palette::Sixteen => Style::default().fg(Color::DarkGray),
        }
    }
    pub fn title(&self) -> Style {
        Style::default().add_modifier(Modifier::BOLD)
    }
    /// The selected dashboard control: reversed video reads without colour too.
    pub fn selected(&self) -> Style {
        Style::default().add_modifier(Modifier::REVERSED)
    }
    /// A chart line's marker: with colour every line is braille; without, each line has
    /// its own glyph so they stay apart (`key` gives it for the legend).
    pub fn marker(&self, line: Line) -> Marker {
        if self.color() {
            return Marker::Braille;
        }
        match line {
            Line::Cabin => Marker::Braille,
            Line::Vent => Marker::Dot,
            Line::Ambient => Marker::Custom('+'),
            Line::Setpoint => Marker::Custom('='),
        }
    }

    /// The legend's sample of a line's marker, shown only without colour.
    pub fn key(&self, line: Line) -> &'static str {
        if self.color() {
            return "";
        }
        match line {
            Line::Cabin => "⠤",
            Line::Vent => "•",
            Line::Ambient => "+",
            Line::Setpoint => "=",
        }
    }

    pub fn alert(&self) -> Style {
        self.light(Color::LightRed, Color::Red)
            .add_modifier(Modifier::BOLD)
    }

    /// Every colour this theme draws with.
    pub fn colors(&self) -> Vec<Color> {
        let all = [
            self.cabin(),
            self.vent(),
            self.ambient(),
            self.setpoint(),
            self.evap(),
            self.heats(),
            self.cools(),
            self.dim(),
            self.title(),
            self.selected(),
            self.alert(),
        ];
        all.iter().filter_map(|s| s.fg).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_palette_follows_the_terminal() {
        use Palette::{Eight, Sixteen};
        let d = Palette::detect;
        assert_eq!(d(None, Some("xterm"), None), Eight);
        assert_eq!(d(None, Some("screen"), None), Eight);
        assert_eq!(d(None, Some("linux"), None), Eight);
        assert_eq!(d(None, Some("xterm-256color"), None), Sixteen);
        assert_eq!(d(None, Some("screen-256color"), None), Sixteen);
        assert_eq!(d(None, Some("xterm"), Some("truecolor")), Sixteen);
        assert_eq!(d(None, Some("xterm-kitty"), None), Eight);
        assert_eq!(d(None, Some("kitty"), None), Sixteen);
        assert_eq!(d(Some("1"), Some("xterm-256color"), None), Palette::None);
        assert_eq!(d(Some(""), Some("xterm-256color"), None), Sixteen);
        assert_eq!(d(None, Some("dumb"), None), Palette::None);
    }

    /// With 8 colours only the base 8 are drawn (no grey, no light ones: `xterm`'s terminfo
    /// has 8, and bright black there is black on black); with none, no colour at all.
    #[test]
    fn eight_colours_use_only_the_base_eight() {
        let base = [
            Color::Black,
            Color::Red,
            Color::Green,
            Color::Yellow,
            Color::Blue,
            Color::Magenta,
            Color::Cyan,
            Color::Gray,
        ];
        let eight = Theme {
            palette: Palette::Eight,
        };
        for c in eight.colors() {
            assert!(base.contains(&c), "{c:?} is not one of the 8");
        }
        assert!(!eight.colors().is_empty());
        assert!(Theme::PLAIN.colors().is_empty());
        assert!(
            Theme {
                palette: Palette::Sixteen
            }
            .colors()
            .contains(&Color::DarkGray)
        );
    }
}
