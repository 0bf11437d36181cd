//! The grammar of variable names under `variableNamingConvention="structured"`
//! (FMI 2.0, section 2.2.9):
//!
//! ```text
//! name          = identifier | "der(" identifier ["," unsignedInteger] ")"
//! identifier    = bname [arrayIndices] {"." bname [arrayIndices]}
//! bname         = nondigit {digit | nondigit} | qname
//! nondigit      = "_" | "a".."z" | "A".."Z"
//! qname         = "'" (qchar | escape) {qchar | escape} "'"
//! qchar         = nondigit | digit | one of  ! # $ % & ( ) * + , - . / : ; < > = ? @ [ ] ^ { } | ~ space
//! escape        = "\'" | "\"" | "\?" | "\\" | "\a" | "\b" | "\f" | "\n" | "\r" | "\t" | "\v"
//! arrayIndices  = "[" unsignedInteger {"," unsignedInteger} "]"
//! ```
//!
//! No whitespace is allowed outside quoted names.

/// Whether `name` is a legal structured variable name.
pub fn is_structured_name(name: &str) -> bool {
    let mut p = Parser {
        rest: name.as_bytes(),
    };
    let ok = if p.eat_str(b"der(") {
        p.identifier() && (!p.eat(b',') || p.unsigned_integer()) && p.eat(b')')
    } else {
        p.identifier()
    };
    ok && p.rest.is_empty()
}

struct Parser<'a> {
    rest: &'a [u8],
}

impl Parser<'_> {
    fn peek(&self) -> Option<u8> {
        self.rest.first().copied()
    }

    fn eat(&mut self, byte: u8) -> bool {
        if self.peek() == Some(byte) {
            self.rest = &self.rest[1..];
            true
        } else {
            false
        }
    }

    fn eat_str(&mut self, s: &[u8]) -> bool {
        if self.rest.starts_with(s) {
            self.rest = &self.rest[s.len()..];
            true
        } else {
            false
        }
    }

    fn eat_if(&mut self, pred: impl Fn(u8) -> bool) -> bool {
        match self.peek() {
            Some(b) if pred(b) => {
                self.rest = &self.rest[1..];
                true
            }
            _ => false,
        }
    }

    fn identifier(&mut self) -> bool {
        loop {
            if !self.bname() {
                return false;
            }
            if self.peek() == Some(b'[') && !self.array_indices() {
                return false;
            }
            if !self.eat(b'.') {
                return true;
            }
        }
    }

    fn bname(&mut self) -> bool {
        if self.eat_if(is_nondigit) {
            while self.eat_if(|b| is_nondigit(b) || b.is_ascii_digit()) {}
            true
        } else if self.eat(b'\'') {
            let mut count = 0;
            loop {
                if self.eat(b'\\') {
                    if !self.eat_if(|b| b"'\"?\\abfnrtv".contains(&b)) {
                        return false;
                    }
                } else if !self.eat_if(is_qchar) {
                    break;
                }
                count += 1;
            }
            count > 0 && self.eat(b'\'')
        } else {
            false
        }
    }

    fn array_indices(&mut self) -> bool {
        if !self.eat(b'[') || !self.unsigned_integer() {
            return false;
        }
        while self.eat(b',') {
            if !self.unsigned_integer() {
                return false;
            }
        }
        self.eat(b']')
    }

    fn unsigned_integer(&mut self) -> bool {
        let mut any = false;
        while self.eat_if(|b| b.is_ascii_digit()) {
            any = true;
        }
        any
    }
}

fn is_nondigit(b: u8) -> bool {
    b == b'_' || b.is_ascii_alphabetic()
}

fn is_qchar(b: u8) -> bool {
    is_nondigit(b) || b.is_ascii_digit() || b"!#$%&()*+,-./:;<>=?@[]^{}|~ ".contains(&b)
}

#[cfg(test)]
mod tests {
    use super::is_structured_name;

    #[test]
    fn examples_from_the_standard_are_accepted() {
        for name in [
            "vehicle.engine.speed",
            "resistor12.u",
            "v_min",
            "robot.axis.'motor #234'",
            "der(pipe[3,4].T[14],2)",
            "der(x)",
            "T[1,2,1]",
            "'a\\'b'",
            "_x",
        ] {
            assert!(is_structured_name(name), "{name}");
        }
    }

    #[test]
    fn names_outside_the_grammar_are_rejected() {
        for name in [
            "", "1x", "a..b", "a.", "a[]", "a[1, 2]", "a b", "der(x", "der(x,)", "der(der(x))",
            "''", "'unterminated", "'bad\\q'", "x)", "a[1]b", "π",
        ] {
            assert!(!is_structured_name(name), "{name}");
        }
    }
}
