//! Expressions, one function per level of Modelica's expression grammar (§3.3, A.2.7),
//! lowest precedence first:
//!
//! ```text
//! expression         = if-expression | simple-expression
//! simple-expression  = logical-expression [ ":" logical-expression [ ":" logical-expression ] ]
//! logical-expression = logical-term { "or" logical-term }
//! logical-term       = logical-factor { "and" logical-factor }
//! logical-factor     = [ "not" ] relation
//! relation           = arithmetic [ ("<"|"<="|">"|">="|"=="|"<>") arithmetic ]
//! arithmetic         = [ "+" | "-" ] term { ("+"|"-"|".+"|".-") term }
//! term               = factor { ("*"|"/"|".*"|"./") factor }
//! factor             = primary [ ("^"|".^") primary ]
//! primary            = number | string | true | false | component-reference
//!                    | name "(" arguments ")" | "(" expression ")" | der(…) | initial()
//!                    | "{" expressions "}" | "{" expression "for" for-indices "}"
//!                    | "[" expressions { ";" expressions } "]"
//! component-reference = IDENT [ subscripts ] { "." IDENT [ subscripts ] }
//! subscripts         = "[" subscript { "," subscript } "]"      (subscript: ":" or an expression)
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

    /// A logical expression or a range `start:stop`, `start:step:stop`.
    pub(super) fn simple_expression(&mut self) -> PResult<Expr> {
        let start = self.logical_expression()?;
        if !self.eat(&TokenKind::Colon) {
            return Ok(start);
        }
        let second = self.logical_expression()?;
        let (step, stop) = if self.eat(&TokenKind::Colon) {
            (Some(Box::new(second)), self.logical_expression()?)
        } else {
            (None, second)
        };
        let span = start.span.to(stop.span);
        Ok(Expr {
            kind: ExprKind::Range {
                start: Box::new(start),
                step,
                stop: Box::new(stop),
            },
            span,
        })
    }

    /// `i in range {, j in range}` after `for` (read).
    pub(super) fn for_indices(&mut self) -> PResult<Vec<ForIndex>> {
        let mut indices = Vec::new();
        loop {
            let index = self.ident("the name of the loop index")?;
            let range = if self.eat_keyword(Keyword::In) {
                Some(self.expression()?)
            } else if self.at_keyword(Keyword::Loop) || self.at(&TokenKind::RBrace) || self.at(&TokenKind::RParen) || self.at(&TokenKind::Comma) {
                None
            } else {
                return Err(self.expected("`in` after the loop index"));
            };
            indices.push(ForIndex { index, range });
            if !self.eat(&TokenKind::Comma) {
                return Ok(indices);
            }
        }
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
                TokenKind::DotPlus => Some(BinaryOp::ElemAdd),
                TokenKind::DotMinus => Some(BinaryOp::ElemSub),
                _ => None,
            },
            Self::term,
            first,
        )?;
        Ok(expr)
    }

    /// `factor { (*|/) factor }`.
    fn term(&mut self) -> PResult<Expr> {
        let first = self.factor()?;
        self.chain(
            |k| match k {
                TokenKind::Star => Some(BinaryOp::Mul),
                TokenKind::Slash => Some(BinaryOp::Div),
                TokenKind::DotStar => Some(BinaryOp::ElemMul),
                TokenKind::DotSlash => Some(BinaryOp::ElemDiv),
                _ => None,
            },
            Self::factor,
            first,
        )
    }

    /// `primary [(^|.^) primary]`; `^` does not chain.
    fn factor(&mut self) -> PResult<Expr> {
        let base = self.primary()?;
        let op = match self.kind() {
            TokenKind::Caret => BinaryOp::Pow,
            TokenKind::DotCaret => BinaryOp::ElemPow,
            _ => return Ok(base),
        };
        let span = self.bump().span;
        self.deepen(1, span)?;
        let exponent = self.primary()?;
        self.shallow(1);
        if matches!(self.kind(), TokenKind::Caret | TokenKind::DotCaret) {
            return Err(Diagnostic::error(
                "unexpected second `^`: exponentiation does not chain in Modelica",
                self.span(),
            )
            .with_label("expected an operator other than `^` here")
            .with_note("write `(a^b)^c` or `a^(b^c)`"));
        }
        Ok(binary(op, base, exponent))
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
            TokenKind::Keyword(Keyword::End) if self.in_subscripts > 0 => {
                self.bump();
                literal(ExprKind::End)
            }
            TokenKind::LBrace | TokenKind::LBracket => self.array_constructor(),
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
            ref kind if element_wise(kind).is_some() => Err(self.expected("an expression").with_note(format!(
                "`{}` is a binary operator: it goes between two operands",
                kind.symbol().unwrap_or(".")
            ))),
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

    /// A component reference `a.b[1].c` (`time` as [`ExprKind::Time`]) or a call `f(…)`.
    fn reference_or_call(&mut self) -> PResult<Expr> {
        let reference = self.component_reference("a name")?;
        if self.at(&TokenKind::LParen) && !reference.has_subscripts() {
            return self.call(reference.name);
        }
        let span = reference.span;
        let kind = if reference.has_subscripts() {
            ExprKind::Indexed(reference)
        } else if reference.name.is("time") {
            ExprKind::Time
        } else {
            ExprKind::Ref(reference.name)
        };
        Ok(Expr { kind, span })
    }

    /// `IDENT [subscripts] { "." IDENT [subscripts] }`.
    pub(super) fn component_reference(&mut self, what: &str) -> PResult<ComponentRef> {
        let (mut parts, mut subscripts) = (Vec::new(), Vec::new());
        if self.at(&TokenKind::Dot) {
            // A global name (of a class's constant): an empty first part.
            let dot = self.bump().span;
            parts.push(Ident { text: String::new(), span: Span::at(dot.start) });
            subscripts.push(Vec::new());
        }
        parts.push(self.ident(what)?);
        subscripts.push(self.subscripts()?);
        while self.at(&TokenKind::Dot) {
            self.bump();
            parts.push(self.ident("an identifier after `.`")?);
            subscripts.push(self.subscripts()?);
        }
        let span = parts[0].span.to(Span::at(self.prev_end()));
        let name_span = parts[0].span.to(parts[parts.len() - 1].span);
        Ok(ComponentRef { name: Name { parts, span: name_span }, subscripts, span })
    }

    /// `"[" subscript {"," subscript} "]"`, if one is next; a subscript is `:` or an expression.
    pub(super) fn subscripts(&mut self) -> PResult<Vec<Subscript>> {
        if !self.at(&TokenKind::LBracket) {
            return Ok(Vec::new());
        }
        let open = self.bump().span;
        self.enter(open)?;
        self.in_subscripts += 1;
        let mut out = Vec::new();
        loop {
            if self.at(&TokenKind::Colon) {
                out.push(Subscript::Colon(self.bump().span));
            } else {
                out.push(Subscript::Expr(self.expression()?));
            }
            if !self.eat(&TokenKind::Comma) {
                break;
            }
        }
        self.in_subscripts -= 1;
        self.expect(&TokenKind::RBracket, "to close the subscripts")?;
        self.leave();
        Ok(out)
    }

    /// The arguments of a call `f(a, b, name = c)`: positional ones first, then named ones.
    pub(super) fn call(&mut self, function: Name) -> PResult<Expr> {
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
                        // A reduction `f(e for i in r)`: its one argument.
                        self.bump();
                        let indices = self.for_indices()?;
                        let span = arg.span.to(Span::at(self.prev_end()));
                        args.push(Expr { kind: ExprKind::Comprehension { body: Box::new(arg), indices }, span });
                        if !named.is_empty() || args.len() > 1 {
                            return Err(self.expected("`)`: a reduction `f(e for i in r)` has one argument"));
                        }
                        break;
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

    /// `{a, b}`, `{e for i in r}` or `[a, b; c, d]`.
    pub(super) fn array_constructor(&mut self) -> PResult<Expr> {
        let open = self.bump(); // `{` or `[`
        self.enter(open.span)?;
        let (close, kind) = if open.kind == TokenKind::LBrace {
            let mut items = self.expression_list(&TokenKind::RBrace)?;
            if self.at_keyword(Keyword::For) {
                if items.len() != 1 {
                    return Err(self.expected("`}`: an array comprehension `{e for i in r}` has one expression before `for`"));
                }
                self.bump();
                let indices = self.for_indices()?;
                let close = self.expect(&TokenKind::RBrace, "to close the array comprehension")?;
                self.leave();
                let body = Box::new(items.remove(0));
                return Ok(Expr { kind: ExprKind::Comprehension { body, indices }, span: open.span.to(close) });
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
