//! Equations (`equation` sections) and statements (`algorithm` sections), each parsed with
//! its trailing comment and `;`:
//!
//! ```text
//! equation  = simple-expression "=" expression comment ";"
//!           | "if" expression "then" { equation } { "elseif" … } [ "else" { equation } ]
//!             "end" "if" comment ";"
//!           | "when" condition "then" { equation } { "elsewhen" … } "end" "when" comment ";"
//!             (condition: an expression or a vector of them, `{c1, c2}`)
//!           | ( "assert" | "reinit" | "terminate" ) function-call-args comment ";"
//!           | "connect" "(" component-reference "," component-reference ")" comment ";"
//!           | "for" for-indices "loop" { equation } "end" "for" comment ";"
//! statement = component-reference ":=" expression | "return" | "break"
//!           | "if" … "end" "if" | "for" IDENT "in" range "loop" { statement } "end" "for"
//!           | "while" expression "loop" { statement } "end" "while"      (then comment ";")
//! ```
//!
//! `assert`, `reinit` and `terminate` calls as equations are read; other function-call
//! equations, `when` statements, function-call statements (`assert` and `terminate` in algorithms) and
//! multiple-output assignments are reported as unsupported.

use super::{PResult, Parser};
use crate::syntax::ast::*;
use crate::syntax::diagnostic::Diagnostic;
use crate::syntax::lexer::{Keyword, TokenKind};

/// A call written as an equation or a statement: `assert(…)` and `terminate(…)` by name.
fn call_as_equation(function: &Name, span: Span, what: &str) -> Diagnostic {
    if function.is("assert") || function.is("terminate") {
        Diagnostic::unsupported(&function.to_string(), span)
    } else {
        Diagnostic::unsupported(&format!("function-call {what}s"), span)
    }
}

impl Parser<'_> {
    /// Whether the current token starts a new section of the class body (so an unfinished
    /// construct ends here).
    fn at_section_start(&self) -> bool {
        match self.kind() {
            TokenKind::Keyword(
                Keyword::Equation | Keyword::Algorithm | Keyword::Public | Keyword::Protected,
            ) => true,
            TokenKind::Keyword(Keyword::Initial) => {
                self.nth_is_keyword(1, Keyword::Equation)
                    || self.nth_is_keyword(1, Keyword::Algorithm)
            }
            TokenKind::Eof | TokenKind::Error(_) => true,
            _ => false,
        }
    }

    /// `end <keyword>` closing a construct that began at `start`.
    fn close(&mut self, keyword: Keyword, construct: &str, start: Span) -> PResult<()> {
        if self.at_keyword(Keyword::End) && self.nth_is_keyword(1, keyword) {
            self.bump();
            self.bump();
            return Ok(());
        }
        // Only errors from here: locating the start costs a scan of the text.
        let line = self.file.location(start.start).line;
        let note = format!("the {construct} begins at line {line}");
        let wanted = format!("`end {};`", keyword.text());
        if !self.at_keyword(Keyword::End) {
            let what = format!("{wanted} to close the {construct}");
            return Err(self.expected_with_note(&what, note));
        }
        let end = self.bump().span;
        let next = self.peek();
        let found = match &next.kind {
            TokenKind::Keyword(k) => format!("`end {}`", k.text()),
            TokenKind::Ident(name) => format!("`end {name}`"),
            TokenKind::Error(d) => return Err((**d).clone()),
            other => format!("`end` followed by {other}"),
        };
        Err(Diagnostic::error(
            format!("expected {wanted} to close the {construct}, found {found}"),
            end.to(next.span),
        )
        .with_label(format!("expected `end {}`", keyword.text()))
        .with_note(note))
    }

    // ----- equations ---------------------------------------------------------------------

    pub(super) fn equation(&mut self) -> PResult<Equation> {
        match self.kind() {
            TokenKind::Keyword(Keyword::If) => return self.if_equation(),
            TokenKind::Keyword(Keyword::For) => return self.for_equation(),
            TokenKind::Keyword(Keyword::When) => return self.when_equation(),
            TokenKind::Keyword(Keyword::Connect) => return self.connect_equation(),
            _ => {}
        }
        let lhs = self.simple_expression()?;
        if !self.at(&TokenKind::Equals) {
            if let ExprKind::Call { function, .. } = &lhs.kind {
                let make: Option<fn(Expr, Span) -> Equation> = if function.is("assert") {
                    Some(|call, span| Equation::Assert { call, span })
                } else if function.is("reinit") {
                    Some(|call, span| Equation::Reinit { call, span })
                } else if function.is("terminate") {
                    Some(|call, span| Equation::Terminate { call, span })
                } else {
                    None
                };
                if let Some(make) = make {
                    let span = lhs.span;
                    self.comment()?;
                    self.expect(&TokenKind::Semicolon, "after the equation")?;
                    return Ok(make(lhs, span));
                }
                return Err(call_as_equation(function, lhs.span, "equation"));
            }
            let d = self.expected("`=` in the equation");
            return Err(match self.kind() {
                TokenKind::Assign => {
                    d.with_note("`:=` assigns in algorithm sections; an equation is `lhs = rhs`")
                }
                TokenKind::Ident(_) if matches!(lhs.kind, ExprKind::Ref(_)) => d.with_note(
                    "declarations go before `equation`, or after `public` or `protected`",
                ),
                _ => d,
            });
        }
        self.bump(); // `=`
        let rhs = self.expression()?;
        let span = lhs.span.to(rhs.span);
        let (description, annotation) = self.comment()?;
        self.expect(&TokenKind::Semicolon, "after the equation")?;
        Ok(Equation::Simple {
            lhs,
            rhs,
            description,
            annotation,
            span,
        })
    }

    /// Equations up to `elseif`, `else`, `elsewhen` or `end`.
    fn equations_until_branch_end(&mut self) -> PResult<Vec<Equation>> {
        let mut equations = Vec::new();
        while !matches!(
            self.kind(),
            TokenKind::Keyword(Keyword::Elseif | Keyword::Else | Keyword::Elsewhen | Keyword::End)
        ) && !self.at_section_start()
        {
            equations.push(self.equation()?);
        }
        Ok(equations)
    }

    fn if_equation(&mut self) -> PResult<Equation> {
        let start = self.bump().span; // `if`
        self.enter(start)?;
        let mut branches = Vec::new();
        let mut otherwise = Vec::new();
        loop {
            let condition = self.expression()?;
            self.expect_keyword(Keyword::Then, "after the condition of the if-equation")?;
            branches.push((condition, self.equations_until_branch_end()?));
            if self.eat_keyword(Keyword::Elseif) {
                continue;
            }
            if self.eat_keyword(Keyword::Else) {
                otherwise = self.equations_until_branch_end()?;
            }
            break;
        }
        self.close(Keyword::If, "if-equation", start)?;
        let span = start.to(Span::at(self.prev_end()));
        let (description, annotation) = self.comment()?;
        self.expect(&TokenKind::Semicolon, "after `end if`")?;
        self.leave();
        Ok(Equation::If {
            branches,
            otherwise,
            description,
            annotation,
            span,
        })
    }

    /// `for i in r, j in s loop { equation } end for comment;`.
    fn for_equation(&mut self) -> PResult<Equation> {
        let start = self.bump().span; // `for`
        self.enter(start)?;
        let indices = self.for_indices()?;
        self.expect_keyword(Keyword::Loop, "after the range of the for-equation")?;
        let mut body = Vec::new();
        while !self.at_keyword(Keyword::End) && !self.at_section_start() {
            body.push(self.equation()?);
        }
        self.close(Keyword::For, "for-equation", start)?;
        let span = start.to(Span::at(self.prev_end()));
        self.comment()?;
        self.expect(&TokenKind::Semicolon, "after `end for`")?;
        self.leave();
        Ok(Equation::For { indices, body, span })
    }

    /// `connect(a, b)` of two component references.
    fn connect_equation(&mut self) -> PResult<Equation> {
        let start = self.bump().span; // `connect`
        self.expect(&TokenKind::LParen, "after `connect`")?;
        let a = self.component_reference("a connector")?;
        self.expect(&TokenKind::Comma, "between the two connectors of `connect`")?;
        let b = self.component_reference("a connector")?;
        let close = self.expect(&TokenKind::RParen, "after the connectors of `connect`")?;
        let span = start.to(close);
        self.comment()?;
        self.expect(&TokenKind::Semicolon, "after the equation")?;
        Ok(Equation::Connect { a, b, span })
    }

    fn when_equation(&mut self) -> PResult<Equation> {
        let start = self.bump().span; // `when`
        self.enter(start)?;
        let mut branches = Vec::new();
        loop {
            // A vector of conditions, `when {c1, c2} then`, is the one array moc reads.
            let condition = if self.at(&TokenKind::LBrace) { self.array_constructor()? } else { self.expression()? };
            self.expect_keyword(Keyword::Then, "after the condition of the when-equation")?;
            branches.push((condition, self.equations_until_branch_end()?));
            if !self.eat_keyword(Keyword::Elsewhen) {
                break;
            }
        }
        self.close(Keyword::When, "when-equation", start)?;
        let span = start.to(Span::at(self.prev_end()));
        self.comment()?;
        self.expect(&TokenKind::Semicolon, "after `end when`")?;
        self.leave();
        Ok(Equation::When { branches, span })
    }

    // ----- statements --------------------------------------------------------------------

    pub(super) fn statement(&mut self) -> PResult<Statement> {
        let start = self.span();
        let statement = match self.kind() {
            TokenKind::Keyword(Keyword::If) => self.if_statement()?,
            TokenKind::Keyword(Keyword::For) => self.for_statement()?,
            TokenKind::Keyword(Keyword::While) => self.while_statement()?,
            TokenKind::Keyword(Keyword::When) => {
                return Err(Diagnostic::unsupported("when", start))
            }
            TokenKind::Keyword(Keyword::Connect) => {
                return Err(Diagnostic::unsupported("connect", start))
            }
            TokenKind::Keyword(Keyword::Return) => {
                self.bump();
                Statement::Return { span: start }
            }
            TokenKind::Keyword(Keyword::Break) => {
                self.bump();
                Statement::Break { span: start }
            }
            TokenKind::LParen => {
                return Err(Diagnostic::unsupported(
                    "multiple outputs",
                    self.balanced_span(),
                ))
            }
            TokenKind::Ident(_) | TokenKind::Dot => self.assignment()?,
            _ => return Err(self.expected("a statement")),
        };
        self.comment()?;
        self.expect(&TokenKind::Semicolon, "after the statement")?;
        Ok(statement)
    }

    /// `target := value` or `assert(…)`; any other call `f(x)` as a statement is unsupported.
    fn assignment(&mut self) -> PResult<Statement> {
        let target = self.component_reference("the assigned variable")?;
        match self.kind() {
            TokenKind::LParen if target.name.is("assert") && !target.has_subscripts() => {
                let call = self.call(target.name)?;
                let span = call.span;
                return Ok(Statement::Assert { call, span });
            }
            TokenKind::LParen => {
                let span = target.span.to(self.balanced_span());
                return Err(call_as_equation(&target.name, span, "statement"));
            }
            TokenKind::Assign => {}
            TokenKind::Equals => {
                return Err(self
                    .expected("`:=` in the assignment")
                    .with_note("in algorithm sections assignment is `:=`; `=` is for equations"))
            }
            _ => return Err(self.expected("`:=` in the assignment")),
        }
        self.bump(); // `:=`
        let value = self.expression()?;
        let span = target.span.to(value.span);
        Ok(Statement::Assign {
            target,
            value,
            span,
        })
    }

    /// Statements up to `elseif`, `else` or `end`.
    fn statements_until_end(&mut self) -> PResult<Vec<Statement>> {
        let mut statements = Vec::new();
        while !matches!(
            self.kind(),
            TokenKind::Keyword(Keyword::Elseif | Keyword::Else | Keyword::End)
        ) && !self.at_section_start()
        {
            statements.push(self.statement()?);
        }
        Ok(statements)
    }

    fn if_statement(&mut self) -> PResult<Statement> {
        let start = self.bump().span; // `if`
        self.enter(start)?;
        let mut branches = Vec::new();
        let mut otherwise = Vec::new();
        loop {
            let condition = self.expression()?;
            self.expect_keyword(Keyword::Then, "after the condition of the if-statement")?;
            branches.push((condition, self.statements_until_end()?));
            if self.eat_keyword(Keyword::Elseif) {
                continue;
            }
            if self.eat_keyword(Keyword::Else) {
                otherwise = self.statements_until_end()?;
            }
            break;
        }
        self.close(Keyword::If, "if-statement", start)?;
        self.leave();
        Ok(Statement::If {
            branches,
            otherwise,
            span: start.to(Span::at(self.prev_end())),
        })
    }

    fn for_statement(&mut self) -> PResult<Statement> {
        let start = self.bump().span; // `for`
        self.enter(start)?;
        let indices = self.for_indices()?;
        self.expect_keyword(Keyword::Loop, "after the range of the for-loop")?;
        let body = self.loop_body("for-loop", start)?;
        self.close(Keyword::For, "for-loop", start)?;
        self.leave();
        Ok(Statement::For {
            indices,
            body,
            span: start.to(Span::at(self.prev_end())),
        })
    }

    fn while_statement(&mut self) -> PResult<Statement> {
        let start = self.bump().span; // `while`
        self.enter(start)?;
        let condition = self.expression()?;
        self.expect_keyword(Keyword::Loop, "after the condition of the while-loop")?;
        let body = self.loop_body("while-loop", start)?;
        self.close(Keyword::While, "while-loop", start)?;
        self.leave();
        Ok(Statement::While {
            condition,
            body,
            span: start.to(Span::at(self.prev_end())),
        })
    }

    /// Statements up to `end`; `else`/`elseif` here belong to no if.
    fn loop_body(&mut self, construct: &str, start: Span) -> PResult<Vec<Statement>> {
        let body = self.statements_until_end()?;
        if matches!(
            self.kind(),
            TokenKind::Keyword(Keyword::Elseif | Keyword::Else)
        ) {
            let line = self.file.location(start.start).line;
            let keyword = match construct {
                "for-loop" => "for",
                _ => "while",
            };
            return Err(self
                .expected(&format!("a statement or `end {keyword};`"))
                .with_note(format!("the {construct} begins at line {line}")));
        }
        Ok(body)
    }
}
