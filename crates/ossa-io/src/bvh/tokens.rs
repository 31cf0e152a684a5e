//! The words of a BVH file, with their lines.

use super::error::ParseError;

/// A word of the file and the line it is on (1-based).
#[derive(Copy, Clone, Debug)]
pub(super) struct Token<'a> {
    /// The word.
    pub text: &'a str,
    /// Its line.
    pub line: usize,
}

/// Reads words one by one, remembering lines.
pub(super) struct Tokens<'a> {
    words: Vec<Token<'a>>,
    next: usize,
    last_line: usize,
}

/// The words that open and close a block, split off the names they touch.
const BRACES: [char; 2] = ['{', '}'];
/// The word that opens a block.
const OPEN: &str = "{";

impl<'a> Tokens<'a> {
    /// The words of `text`; braces are words of their own even when they touch a name.
    pub fn new(text: &'a str) -> Tokens<'a> {
        let mut words = Vec::new();
        for (i, line) in text.lines().enumerate() {
            for word in line.split_whitespace() {
                // A brace may touch a name (Hips and its opening brace); split it off.
                let mut rest = word;
                while !rest.is_empty() {
                    let cut = rest.find(BRACES).unwrap_or(rest.len());
                    let (head, tail) = rest.split_at(if cut == 0 { 1 } else { cut });
                    words.push(Token {
                        text: head,
                        line: i + 1,
                    });
                    rest = tail;
                }
            }
        }
        let last_line = text.lines().count().max(1);
        Tokens {
            words,
            next: 0,
            last_line,
        }
    }

    /// The next word, not taken.
    pub fn peek(&self) -> Option<Token<'a>> {
        self.words.get(self.next).copied()
    }

    /// Skips the next word.
    pub fn skip(&mut self) {
        self.next += 1;
    }

    /// The line of the next word (or the last line at the end of the file).
    pub fn line(&self) -> usize {
        self.peek().map_or(self.last_line, |t| t.line)
    }

    /// Takes the next word; `what` names what was expected if the file ends.
    pub fn take(&mut self, what: &str) -> Result<Token<'a>, ParseError> {
        let t = self.peek().ok_or_else(|| ParseError::UnexpectedEnd {
            line: self.last_line,
            what: what.to_string(),
        })?;
        self.next += 1;
        Ok(t)
    }

    /// Takes the next word, which must be `word` (any case).
    pub fn expect(&mut self, word: &str) -> Result<Token<'a>, ParseError> {
        let t = self.take(&format!("'{word}'"))?;
        if t.text.eq_ignore_ascii_case(word) {
            Ok(t)
        } else {
            Err(ParseError::Expected {
                line: t.line,
                word: word.to_string(),
                found: t.text.to_string(),
            })
        }
    }

    /// Takes the next word as a finite number; `what` names it in errors.
    pub fn number(&mut self, what: &str) -> Result<f64, ParseError> {
        self.number_with(|| what.to_string())
    }

    /// [`Tokens::number`] with the name made only on error (MOTION has many numbers).
    pub fn number_with(&mut self, what: impl FnOnce() -> String) -> Result<f64, ParseError> {
        let Some(t) = self.peek() else {
            return Err(ParseError::UnexpectedEnd {
                line: self.last_line,
                what: what(),
            });
        };
        self.next += 1;
        match t.text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(ParseError::NotFinite {
                line: t.line,
                what: what(),
                text: t.text.to_string(),
            }),
            Err(_) => Err(ParseError::NotANumber {
                line: t.line,
                what: what(),
                text: t.text.to_string(),
            }),
        }
    }

    /// How many words are left.
    pub fn remaining(&self) -> usize {
        self.words.len() - self.next
    }

    /// The rest of the words on the current word's line (a joint name may contain spaces).
    pub fn rest_of_line(&mut self, what: &str) -> Result<String, ParseError> {
        let first = self.take(what)?;
        let mut name = first.text.to_string();
        while let Some(t) = self
            .peek()
            .filter(|t| t.line == first.line && t.text != OPEN)
        {
            name.push(' ');
            name.push_str(t.text);
            self.next += 1;
        }
        Ok(name)
    }
}
