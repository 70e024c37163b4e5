//! Colours: the 16 named ANSI colours only (they follow the user's terminal palette, over
//! SSH too), or none at all when `NO_COLOR` is set.

use ratatui::style::{Color, Modifier, Style};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Theme {
    pub color: bool,
}

impl Theme {
    pub fn from_env() -> Theme {
        Theme {
            color: std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty()),
        }
    }

    fn fg(&self, c: Color) -> Style {
        if self.color {
            Style::default().fg(c)
        } else {
            Style::default()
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
    pub fn evap(&self) -> Style {
        self.fg(Color::Blue)
    }
    pub fn heats(&self) -> Style {
        self.fg(Color::LightRed)
    }
    pub fn cools(&self) -> Style {
        self.fg(Color::LightBlue)
    }
    pub fn dim(&self) -> Style {
        if self.color {
            Style::default().fg(Color::DarkGray)
        } else {
            Style::default()
        }
    }
    pub fn title(&self) -> Style {
        Style::default().add_modifier(Modifier::BOLD)
    }
    /// The selected dashboard control: reversed video reads without colour too.
    pub fn selected(&self) -> Style {
        Style::default().add_modifier(Modifier::REVERSED)
    }
    pub fn alert(&self) -> Style {
        self.fg(Color::LightRed).add_modifier(Modifier::BOLD)
    }
}
