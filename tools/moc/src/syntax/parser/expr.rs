//! Expressions, one function per level of Modelica's expression grammar (§3.3, A.2.7),
//! lowest precedence first:
//!
//! ```text
//! expression         = if-expression | simple-expression
//! simple-expression  = logical-expression            (ranges `a:b` only in for-loops)
//! logical-expression = logical-term { "or" logical-term }
//! logical-term       = logical-factor { "and" logical-factor }
//! logical-factor     = [ "not" ] relation
//! relation           = arithmetic [ ("<"|"<="|">"|">="|"=="|"<>") arithmetic ]
//! arithmetic         = [ "+" | "-" ] term { ("+"|"-") term }
//! term               = factor { ("*"|"/") factor }
//! factor             = primary [ "^" primary ]
//! primary            = number | string | true | false | component-reference
//!                    | name "(" arguments ")" | "(" expression ")" | der(…) | initial()
//! ```
//!
//! So `-a^2` is `-(a^2)`, `a - b - c` is `(a - b) - c`, and the grammar itself rejects
//! `a^b^c`, `a < b < c`, `not not a` and a sign after an operator (`a * -b`); each gets a
//! message saying how to write it.

use super::{PResult, Parser};
use crate::syntax::ast::*;
use crate::syntax::diagnostic::Diagnostic;
use crate::syntax::lexer::{Keyword, TokenKind};

/// The spelling of an element-wise operator token, if it is one.
fn element_wise(kind: &TokenKind) -> Option<&'static str> {
    match kind {
        TokenKind::DotPlus
        | TokenKind::DotMinus
        | TokenKind::DotStar
        | TokenKind::DotSlash
        | TokenKind::DotCaret => kind.symbol(),
        _ => None,
    }
}

fn binary(op: BinaryOp, lhs: Expr, rhs: Expr) -> Expr {
    let span = lhs.span.to(rhs.span);
    Expr {
        kind: ExprKind::Binary {
            op,
            lhs: Box::new(lhs),
            rhs: Box::new(rhs),
        },
        span,
    }
}

impl Parser<'_> {
    /// `if-expression | simple-expression`.
    pub(super) fn expression(&mut self) -> PResult<Expr> {
        if self.at_keyword(Keyword::If) {
            self.if_expression()
        } else {
            self.simple_expression()
        }
    }

    /// A logical expression; a range `a:b` here is unsupported (ranges are for for-loops).
    pub(super) fn simple_expression(&mut self) -> PResult<Expr> {
        let expr = self.logical_expression()?;
        if self.at(&TokenKind::Colon) {
            self.bump();
            let mut end = self.logical_expression()?.span;
            if self.eat(&TokenKind::Colon) {
                end = self.logical_expression()?.span;
            }
            return Err(Diagnostic::unsupported(
                "ranges outside for-loops",
                expr.span.to(end),
            ));
        }
        Ok(expr)
    }

    /// The range of a for-loop: `start:stop` or `start:step:stop`.
    pub(super) fn for_range(&mut self) -> PResult<Range> {
        let start = if self.at_keyword(Keyword::If) {
            self.if_expression()?
        } else {
            self.logical_expression()?
        };
        if !self.eat(&TokenKind::Colon) {
            return Err(Diagnostic::unsupported("for-loops over arrays", start.span)
                .with_note("a for-loop runs over a range `start:stop` or `start:step:stop`"));
        }
        let second = self.logical_expression()?;
        let (step, stop) = if self.eat(&TokenKind::Colon) {
            (Some(second), self.logical_expression()?)
        } else {
            (None, second)
        };
        let span = start.span.to(stop.span);
        Ok(Range {
            start,
            step,
            stop,
            span,
        })
    }

    /// `if c then a { elseif c then a } else b`.
    fn if_expression(&mut self) -> PResult<Expr> {
        let start = self.bump().span; // `if`
        self.enter(start)?;
        self.deepen(1, start)?;
        let mut branches = Vec::new();
        loop {
            let condition = self.expression()?;
            self.expect_keyword(Keyword::Then, "after the condition of the if-expression")?;
            let value = self.expression()?;
            branches.push((condition, value));
            if !self.eat_keyword(Keyword::Elseif) {
                break;
            }
        }
        if !self.at_keyword(Keyword::Else) {
            return Err(self.expected_with_note(
                "`elseif` or `else` in the if-expression",
                "an if-expression always has an `else` branch",
            ));
        }
        self.bump();
        let otherwise = self.expression()?;
        let span = start.to(otherwise.span);
        self.shallow(1);
        self.leave();
        Ok(Expr {
            kind: ExprKind::If {
                branches,
                otherwise: Box::new(otherwise),
            },
            span,
        })
    }

    /// A left-associative chain `operand { op operand }`, each operator adding a level to
    /// the tree's depth.
    fn chain(
        &mut self,
        operator: fn(&TokenKind) -> Option<BinaryOp>,
        operand: fn(&mut Self) -> PResult<Expr>,
        first: Expr,
    ) -> PResult<Expr> {
        let mut lhs = first;
        let mut levels = 0;
        while let Some(op) = operator(self.kind()) {
            let span = self.bump().span;
            self.deepen(1, span)?;
            levels += 1;
            let rhs = operand(self)?;
            lhs = binary(op, lhs, rhs);
        }
        self.shallow(levels);
        Ok(lhs)
    }

    fn logical_expression(&mut self) -> PResult<Expr> {
        let first = self.logical_term()?;
        self.chain(
            |k| (k == &TokenKind::Keyword(Keyword::Or)).then_some(BinaryOp::Or),
            Self::logical_term,
            first,
        )
    }

    fn logical_term(&mut self) -> PResult<Expr> {
        let first = self.logical_factor()?;
        self.chain(
            |k| (k == &TokenKind::Keyword(Keyword::And)).then_some(BinaryOp::And),
            Self::logical_factor,
            first,
        )
    }

    /// `[not] relation`.
    fn logical_factor(&mut self) -> PResult<Expr> {
        if !self.at_keyword(Keyword::Not) {
            return self.relation();
        }
        let start = self.bump().span;
        if self.at_keyword(Keyword::Not) {
            return Err(self
                .expected("an operand after `not`")
                .with_note("write `not (not x)`"));
        }
        self.deepen(1, start)?;
        let operand = self.relation()?;
        self.shallow(1);
        let span = start.to(operand.span);
        Ok(Expr {
            kind: ExprKind::Unary {
                op: UnaryOp::Not,
                operand: Box::new(operand),
            },
            span,
        })
    }

    /// `arithmetic [relational-operator arithmetic]`; comparisons do not chain.
    fn relation(&mut self) -> PResult<Expr> {
        let lhs = self.arithmetic()?;
        let Some(op) = relational(self.kind()) else {
            return Ok(lhs);
        };
        let span = self.bump().span;
        self.deepen(1, span)?;
        let rhs = self.arithmetic()?;
        self.shallow(1);
        if relational(self.kind()).is_some() {
            let token = self.peek();
            return Err(Diagnostic::error(
                format!(
                    "unexpected {} after a comparison: comparisons do not chain in Modelica",
                    token.kind
                ),
                token.span,
            )
            .with_label("a second comparison")
            .with_note("write `a < b and b < c`, or parenthesise one comparison"));
        }
        Ok(binary(op, lhs, rhs))
    }

    /// `[+|-] term { (+|-) term }`.
    fn arithmetic(&mut self) -> PResult<Expr> {
        let sign = match self.kind() {
            TokenKind::Minus => Some(UnaryOp::Neg),
            TokenKind::Plus => Some(UnaryOp::Plus),
            _ => None,
        };
        let first = match sign {
            Some(op) => {
                let start = self.bump().span;
                self.deepen(1, start)?;
                let operand = self.term()?;
                self.shallow(1);
                let span = start.to(operand.span);
                Expr {
                    kind: ExprKind::Unary {
                        op,
                        operand: Box::new(operand),
                    },
                    span,
                }
            }
            None => self.term()?,
        };
        let expr = self.chain(
            |k| match k {
                TokenKind::Plus => Some(BinaryOp::Add),
                TokenKind::Minus => Some(BinaryOp::Sub),
                _ => None,
            },
            Self::term,
            first,
        )?;
        self.reject_element_wise()?;
        Ok(expr)
    }

    /// `factor { (*|/) factor }`.
    fn term(&mut self) -> PResult<Expr> {
        let first = self.factor()?;
        self.chain(
            |k| match k {
                TokenKind::Star => Some(BinaryOp::Mul),
                TokenKind::Slash => Some(BinaryOp::Div),
                _ => None,
            },
            Self::factor,
            first,
        )
    }

    /// `primary [^ primary]`; `^` does not chain.
    fn factor(&mut self) -> PResult<Expr> {
        let base = self.primary()?;
        self.reject_element_wise()?;
        if !self.at(&TokenKind::Caret) {
            return Ok(base);
        }
        let span = self.bump().span;
        self.deepen(1, span)?;
        let exponent = self.primary()?;
        self.shallow(1);
        self.reject_element_wise()?;
        if self.at(&TokenKind::Caret) {
            return Err(Diagnostic::error(
                "unexpected second `^`: exponentiation does not chain in Modelica",
                self.span(),
            )
            .with_label("expected an operator other than `^` here")
            .with_note("write `(a^b)^c` or `a^(b^c)`"));
        }
        Ok(binary(BinaryOp::Pow, base, exponent))
    }

    fn reject_element_wise(&self) -> PResult<()> {
        match element_wise(self.kind()) {
            Some(_) => Err(self.element_wise_error()),
            None => Ok(()),
        }
    }

    /// `unsupported: element-wise operators` at the current token.
    fn element_wise_error(&self) -> Diagnostic {
        let symbol = element_wise(self.kind()).unwrap_or(".");
        Diagnostic::unsupported("element-wise operators", self.span()).with_label(format!(
            "`{symbol}` works on arrays, which moc does not support"
        ))
    }

    fn primary(&mut self) -> PResult<Expr> {
        let token = self.peek().clone();
        let span = token.span;
        let literal = |kind| Ok(Expr { kind, span });
        match token.kind {
            TokenKind::Integer(i) => {
                self.bump();
                literal(ExprKind::Integer(i))
            }
            TokenKind::Real(r) => {
                self.bump();
                literal(ExprKind::Real(r))
            }
            TokenKind::String(s) => {
                self.bump();
                literal(ExprKind::String(s))
            }
            TokenKind::Keyword(Keyword::True) => {
                self.bump();
                literal(ExprKind::Boolean(true))
            }
            TokenKind::Keyword(Keyword::False) => {
                self.bump();
                literal(ExprKind::Boolean(false))
            }
            TokenKind::Ident(_) | TokenKind::Dot => self.reference_or_call(),
            TokenKind::Keyword(k @ (Keyword::Der | Keyword::Initial)) => {
                self.bump();
                let function = Name { parts: vec![Ident { text: k.text().to_string(), span }], span };
                if !self.at(&TokenKind::LParen) {
                    return Err(self.expected(&format!("`(` after `{}`", k.text())));
                }
                self.call(function)
            }
            TokenKind::LParen => self.parenthesised(),
            TokenKind::LBrace | TokenKind::LBracket if self.in_annotation => self.array_constructor(),
            TokenKind::LBrace => Err(Diagnostic::unsupported("array constructor", self.balanced_span())),
            TokenKind::LBracket => Err(Diagnostic::unsupported("array constructor", self.balanced_span())),
            TokenKind::Minus | TokenKind::Plus => Err(self.expected("an expression").with_note(
                "in Modelica a sign may only begin an arithmetic expression: write `a * (-b)`, `a^(-b)`",
            )),
            TokenKind::Keyword(Keyword::If) => Err(self
                .expected("an expression")
                .with_note("an if-expression inside an operation needs parentheses: `(if c then a else b)`")),
            TokenKind::Keyword(Keyword::Not) => {
                Err(self.expected("an expression").with_note("write `not` inside parentheses here: `(not c)`"))
            }
            TokenKind::Keyword(Keyword::Function) => {
                Err(Diagnostic::unsupported("function partial application", span))
            }
            ref kind if element_wise(kind).is_some() => Err(self.element_wise_error()),
            _ => Err(self.expected("an expression")),
        }
    }

    /// `( expression )`, its span widened to the parentheses; `(a, b)` is unsupported.
    fn parenthesised(&mut self) -> PResult<Expr> {
        let open = self.span();
        let open_at = self.pos;
        self.bump();
        self.enter(open)?;
        let mut expr = self.expression()?;
        if self.at(&TokenKind::Comma) {
            self.pos = open_at;
            return Err(Diagnostic::unsupported(
                "multiple outputs",
                self.balanced_span(),
            ));
        }
        let close = self.expect(&TokenKind::RParen, "to close the parenthesis")?;
        self.leave();
        expr.span = open.to(close);
        Ok(expr)
    }

    /// A component reference `a.b.c` (`time` as [`ExprKind::Time`]) or a call `f(…)`.
    fn reference_or_call(&mut self) -> PResult<Expr> {
        let name = self.name("a name")?;
        if self.at(&TokenKind::LBracket) {
            return Err(Diagnostic::unsupported("arrays", self.balanced_span()));
        }
        if self.at(&TokenKind::LParen) {
            return self.call(name);
        }
        let span = name.span;
        let kind = if name.is("time") {
            ExprKind::Time
        } else {
            ExprKind::Ref(name)
        };
        Ok(Expr { kind, span })
    }

    /// The arguments of a call `f(a, b, name = c)`: positional ones first, then named ones.
    fn call(&mut self, function: Name) -> PResult<Expr> {
        let open = self.bump().span; // `(`
        self.enter(open)?;
        let mut args = Vec::new();
        let mut named: Vec<(Ident, Expr)> = Vec::new();
        if !self.at(&TokenKind::RParen) {
            loop {
                if self.at_keyword(Keyword::Function) {
                    return Err(Diagnostic::unsupported(
                        "function partial application",
                        self.span(),
                    ));
                }
                let is_named = matches!(self.kind(), TokenKind::Ident(_))
                    && self.nth(1).kind == TokenKind::Equals;
                if is_named {
                    let name = self.ident("an argument name")?;
                    self.bump(); // `=`
                    let value = self.expression()?;
                    named.push((name, value));
                } else {
                    let arg = self.expression()?;
                    if let Some((first_named, _)) = named.first() {
                        let line = self.file.location(first_named.span.start);
                        return Err(Diagnostic::error(
                            format!(
                                "positional argument after the named argument `{}`",
                                first_named.text
                            ),
                            arg.span,
                        )
                        .with_label("expected a named argument `name = value`")
                        .with_note(format!(
                            "positional arguments come before named ones; `{}` is at {line}",
                            first_named.text
                        )));
                    }
                    if self.at_keyword(Keyword::For) {
                        return Err(Diagnostic::unsupported(
                            "reduction expressions",
                            self.span(),
                        ));
                    }
                    args.push(arg);
                }
                if !self.eat(&TokenKind::Comma) {
                    break;
                }
            }
        }
        let close = self.expect(
            &TokenKind::RParen,
            &format!("to close the arguments of `{function}`"),
        )?;
        self.leave();
        let span = function.span.to(close);
        Ok(Expr {
            kind: ExprKind::Call {
                function,
                args,
                named,
            },
            span,
        })
    }

    /// `{a, b}` or `[a, b; c, d]`, inside annotations only.
    pub(super) fn array_constructor(&mut self) -> PResult<Expr> {
        let open = self.bump(); // `{` or `[`
        self.enter(open.span)?;
        let (close, kind) = if open.kind == TokenKind::LBrace {
            let items = self.expression_list(&TokenKind::RBrace)?;
            if self.at_keyword(Keyword::For) {
                return Err(Diagnostic::unsupported("array comprehensions", self.span()));
            }
            let close = self.expect(&TokenKind::RBrace, "to close the array")?;
            (close, ExprKind::Array(items))
        } else {
            let mut rows = vec![self.expression_list(&TokenKind::RBracket)?];
            while self.eat(&TokenKind::Semicolon) {
                rows.push(self.expression_list(&TokenKind::RBracket)?);
            }
            let close = self.expect(&TokenKind::RBracket, "to close the matrix")?;
            (close, ExprKind::Matrix(rows))
        };
        self.leave();
        Ok(Expr {
            kind,
            span: open.span.to(close),
        })
    }

    /// `[expression {"," expression}]` up to (not including) `close`, `;` or `for`.
    fn expression_list(&mut self, close: &TokenKind) -> PResult<Vec<Expr>> {
        let mut items = Vec::new();
        if self.at(close) || self.at(&TokenKind::Semicolon) {
            return Ok(items);
        }
        loop {
            items.push(self.expression()?);
            if !self.eat(&TokenKind::Comma) {
                return Ok(items);
            }
        }
    }

    /// The span from the current opening bracket to its matching closing one (or to the end
    /// of the file if it has none), for messages about a whole bracketed construct.
    pub(super) fn balanced_span(&self) -> Span {
        let start = self.span();
        let mut depth = 0usize;
        for token in &self.tokens[self.pos.min(self.tokens.len())..] {
            match token.kind {
                TokenKind::LParen | TokenKind::LBracket | TokenKind::LBrace => depth += 1,
                TokenKind::RParen | TokenKind::RBracket | TokenKind::RBrace => {
                    depth = depth.saturating_sub(1);
                    if depth == 0 {
                        return start.to(token.span);
                    }
                }
                TokenKind::Eof | TokenKind::Error(_) => break,
                _ => {}
            }
        }
        start
    }
}

fn relational(kind: &TokenKind) -> Option<BinaryOp> {
    Some(match kind {
        TokenKind::Less => BinaryOp::Lt,
        TokenKind::LessEq => BinaryOp::Le,
        TokenKind::Greater => BinaryOp::Gt,
        TokenKind::GreaterEq => BinaryOp::Ge,
        TokenKind::EqEq => BinaryOp::Eq,
        TokenKind::NotEq => BinaryOp::Ne,
        _ => return None,
    })
}
