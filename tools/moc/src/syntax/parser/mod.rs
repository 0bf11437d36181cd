//! The recursive-descent parser: tokens to the [`ast`](super::ast), one function per rule of
//! the Modelica grammar (Modelica Language Specification 3.5, appendix A.2) restricted to
//! the subset in docs/language.md. This file holds the parser's machinery and the rules for
//! stored definitions, classes, elements and modifications; [`expr`] holds expressions and
//! [`equation`] equations and statements.
//!
//! The parser stops at the first error. Constructs of full Modelica outside the subset are
//! recognised where they start and reported as `unsupported: <construct>` at their span.
//!
//! Recursion is bounded: parentheses, calls, nested classes, modifications and if-branches
//! may nest [`MAX_NESTING`] deep, and an expression tree (operator chains included) may be
//! [`MAX_DEPTH`] deep, so neither parsing nor the later stages' recursive walks over the tree
//! can overflow the stack, whatever the input.

mod equation;
mod expr;

use super::ast::*;
use super::diagnostic::Diagnostic;
use super::lexer::{Keyword, Token, TokenKind};
use super::source::SourceFile;

/// Nesting of recursive constructs (parentheses, calls, classes, modifications, branches).
pub const MAX_NESTING: usize = 100;
/// Depth of an expression tree, where each operator of a chain `a + b + …` adds a level.
pub const MAX_DEPTH: usize = 1000;

pub(crate) type PResult<T> = Result<T, Diagnostic>;

pub(crate) struct Parser<'a> {
    file: &'a SourceFile,
    tokens: Vec<Token>,
    pos: usize,
    /// Current nesting of recursive rules, bounded by [`MAX_NESTING`].
    nesting: usize,
    /// Current depth in the expression tree being built, bounded by [`MAX_DEPTH`].
    depth: usize,
    /// Inside `annotation(...)`: array and matrix constructors are allowed there.
    in_annotation: bool,
    /// Depth of subscripts being read, where `end` is an expression.
    in_subscripts: usize,
}

/// What a composition (class body) section currently holds.
#[derive(Clone, Copy, PartialEq)]
enum Section {
    Elements(Visibility),
    Equations { initial: bool },
    Algorithm { initial: bool },
}

impl<'a> Parser<'a> {
    pub(crate) fn new(file: &'a SourceFile, tokens: Vec<Token>) -> Self {
        Parser {
            file,
            tokens,
            pos: 0,
            nesting: 0,
            depth: 0,
            in_annotation: false,
            in_subscripts: 0,
        }
    }

    // ----- token machinery ---------------------------------------------------------------

    /// The token `n` ahead of the current one; the last token (Eof or Error) repeats.
    fn nth(&self, n: usize) -> &Token {
        let last = self.tokens.len().saturating_sub(1);
        &self.tokens[(self.pos + n).min(last)]
    }

    fn peek(&self) -> &Token {
        self.nth(0)
    }

    fn kind(&self) -> &TokenKind {
        &self.peek().kind
    }

    fn span(&self) -> Span {
        self.peek().span
    }

    /// The end of the previous token: where a construct that ended there ends.
    fn prev_end(&self) -> u32 {
        match self.pos.checked_sub(1).and_then(|i| self.tokens.get(i)) {
            Some(t) => t.span.end,
            None => self.span().start,
        }
    }

    fn bump(&mut self) -> Token {
        let token = self.peek().clone();
        if self.pos + 1 < self.tokens.len() {
            self.pos += 1;
        }
        token
    }

    fn at(&self, kind: &TokenKind) -> bool {
        self.kind() == kind
    }

    fn at_keyword(&self, keyword: Keyword) -> bool {
        self.kind() == &TokenKind::Keyword(keyword)
    }

    fn nth_is_keyword(&self, n: usize, keyword: Keyword) -> bool {
        self.nth(n).kind == TokenKind::Keyword(keyword)
    }

    fn eat(&mut self, kind: &TokenKind) -> bool {
        if self.at(kind) {
            self.bump();
            true
        } else {
            false
        }
    }

    fn eat_keyword(&mut self, keyword: Keyword) -> bool {
        self.eat(&TokenKind::Keyword(keyword))
    }

    /// "expected {what}, found {current token}", labelled at the current token — or the
    /// lexical error if the current token is one.
    fn expected(&self, what: &str) -> Diagnostic {
        let token = self.peek();
        if let TokenKind::Error(d) = &token.kind {
            return (**d).clone();
        }
        Diagnostic::error(format!("expected {what}, found {}", token.kind), token.span)
            .with_label(format!("expected {what}"))
    }

    /// [`Parser::expected`] with a note, which a lexical error does not get.
    fn expected_with_note(&self, what: &str, note: impl Into<String>) -> Diagnostic {
        match &self.kind() {
            TokenKind::Error(d) => (**d).clone(),
            _ => self.expected(what).with_note(note),
        }
    }

    /// Consumes `kind` or fails with "expected `x` {context}, found …".
    fn expect(&mut self, kind: &TokenKind, context: &str) -> PResult<Span> {
        if self.at(kind) {
            return Ok(self.bump().span);
        }
        let token = self.peek();
        if let TokenKind::Error(d) = &token.kind {
            return Err((**d).clone());
        }
        let symbol = match kind {
            TokenKind::Keyword(k) => format!("`{}`", k.text()),
            _ => kind
                .symbol()
                .map_or_else(|| kind.to_string(), |s| format!("`{s}`")),
        };
        Err(Diagnostic::error(
            format!("expected {symbol} {context}, found {}", token.kind),
            token.span,
        )
        .with_label(format!("expected {symbol}")))
    }

    fn expect_keyword(&mut self, keyword: Keyword, context: &str) -> PResult<Span> {
        self.expect(&TokenKind::Keyword(keyword), context)
    }

    /// Enters a recursive rule; pair with [`Parser::leave`].
    fn enter(&mut self, span: Span) -> PResult<()> {
        self.nesting += 1;
        if self.nesting > MAX_NESTING {
            return Err(Diagnostic::error(
                format!("nesting too deep: more than {MAX_NESTING} levels"),
                span,
            )
            .with_label("the limit is reached here")
            .with_note("moc limits nesting so that no input can exhaust its stack"));
        }
        Ok(())
    }

    fn leave(&mut self) {
        self.nesting = self.nesting.saturating_sub(1);
    }

    /// Adds `levels` to the depth of the expression tree being built.
    fn deepen(&mut self, levels: usize, span: Span) -> PResult<()> {
        self.depth += levels;
        if self.depth > MAX_DEPTH {
            return Err(Diagnostic::error(
                format!("expression too deep: more than {MAX_DEPTH} levels of operators"),
                span,
            )
            .with_label("the limit is reached here")
            .with_note("split the expression with auxiliary variables"));
        }
        Ok(())
    }

    fn shallow(&mut self, levels: usize) {
        self.depth = self.depth.saturating_sub(levels);
    }

    // ----- names and comments ------------------------------------------------------------

    fn ident(&mut self, what: &str) -> PResult<Ident> {
        match self.kind().clone() {
            TokenKind::Ident(text) => Ok(Ident {
                text,
                span: self.bump().span,
            }),
            _ => Err(self.expected(what)),
        }
    }

    /// `IDENT { "." IDENT }`; a leading `.` (a global name) is unsupported.
    fn name(&mut self, what: &str) -> PResult<Name> {
        let mut parts = Vec::new();
        if self.at(&TokenKind::Dot) {
            // A global name: an empty first part.
            let dot = self.bump().span;
            parts.push(Ident { text: String::new(), span: Span::at(dot.start) });
        }
        parts.push(self.ident(what)?);
        while self.at(&TokenKind::Dot) {
            self.bump();
            parts.push(self.ident("an identifier after `.`")?);
        }
        let span = parts[0].span.to(parts[parts.len() - 1].span);
        Ok(Name { parts, span })
    }

    /// `[ STRING { "+" STRING } ]`: the strings concatenated.
    fn string_comment(&mut self) -> PResult<Option<String>> {
        let TokenKind::String(first) = self.kind().clone() else {
            return Ok(None);
        };
        self.bump();
        let mut text = first;
        while self.at(&TokenKind::Plus) {
            self.bump();
            match self.kind().clone() {
                TokenKind::String(more) => {
                    self.bump();
                    text.push_str(&more);
                }
                _ => return Err(self.expected("a string after `+` in the description")),
            }
        }
        Ok(Some(text))
    }

    /// `annotation class-modification`, if the next token is `annotation`.
    fn annotation(&mut self) -> PResult<Option<Modification>> {
        if !self.at_keyword(Keyword::Annotation) {
            return Ok(None);
        }
        let start = self.bump().span;
        if !self.at(&TokenKind::LParen) {
            return Err(self.expected("`(` after `annotation`"));
        }
        let outer = self.in_annotation;
        self.in_annotation = true;
        let arguments = self.class_modification()?;
        self.in_annotation = outer;
        Ok(Some(Modification {
            arguments,
            binding: None,
            span: start.to(Span::at(self.prev_end())),
        }))
    }

    /// `string-comment [annotation]`.
    fn comment(&mut self) -> PResult<(Option<String>, Option<Modification>)> {
        let description = self.string_comment()?;
        let annotation = self.annotation()?;
        Ok((description, annotation))
    }

    // ----- stored definition and classes -------------------------------------------------

    /// An expression followed by the end of the input.
    pub(crate) fn whole_expression(&mut self) -> PResult<Expr> {
        let expr = self.expression()?;
        if !self.at(&TokenKind::Eof) {
            return Err(self.expected("an operator or the end of the expression"));
        }
        Ok(expr)
    }

    pub(crate) fn stored_definition(&mut self) -> PResult<StoredDefinition> {
        let mut within = None;
        if self.eat_keyword(Keyword::Within) {
            if !self.at(&TokenKind::Semicolon) {
                within = Some(self.name("a package name after `within`")?);
            }
            self.expect(&TokenKind::Semicolon, "after the `within` clause")?;
        }
        let mut classes = Vec::new();
        loop {
            if self.at(&TokenKind::Eof) {
                if classes.is_empty() {
                    return Err(self.expected("a class definition"));
                }
                break;
            }
            let class = self.class_definition(Visibility::Public, "a class definition")?;
            let context = format!("after the definition of `{}`", class.name.text);
            self.expect(&TokenKind::Semicolon, &context)?;
            classes.push(class);
        }
        Ok(StoredDefinition { within, classes })
    }

    /// `[final] [encapsulated] [partial] class-kind class-specifier`. `what` names the
    /// expected construct in the message when no class keyword is found.
    fn class_definition(&mut self, visibility: Visibility, what: &str) -> PResult<ClassDef> {
        let start = self.span();
        let (mut is_final, mut encapsulated, mut partial) = (false, false, false);
        loop {
            let flag = match self.kind() {
                TokenKind::Keyword(Keyword::Final) => &mut is_final,
                TokenKind::Keyword(Keyword::Encapsulated) => &mut encapsulated,
                TokenKind::Keyword(Keyword::Partial) => &mut partial,
                _ => break,
            };
            if *flag {
                let token = self.peek();
                return Err(Diagnostic::error(
                    format!("duplicate prefix {}", token.kind),
                    token.span,
                )
                .with_label("already given"));
            }
            *flag = true;
            self.bump();
        }
        let expandable = self.at_keyword(Keyword::Expandable) && self.nth_is_keyword(1, Keyword::Connector);
        if expandable {
            self.bump();
        }
        let kind = self.class_kind(what)?;
        self.enter(start)?;
        let class = self.class_specifier(kind, start, partial, encapsulated, is_final, visibility);
        self.leave();
        class.map(|c| ClassDef { expandable, ..c })
    }

    fn class_kind(&mut self, what: &str) -> PResult<ClassKind> {
        let span = self.span();
        let kind = match self.kind() {
            TokenKind::Keyword(Keyword::Model | Keyword::Class) => ClassKind::Model,
            TokenKind::Keyword(Keyword::Block) => ClassKind::Block,
            TokenKind::Keyword(Keyword::Function) => ClassKind::Function,
            TokenKind::Keyword(Keyword::Record) => ClassKind::Record,
            TokenKind::Keyword(Keyword::Type) => ClassKind::Type,
            TokenKind::Keyword(Keyword::Package) => ClassKind::Package,
            TokenKind::Keyword(Keyword::Pure) => {
                self.bump();
                if !self.at_keyword(Keyword::Function) {
                    return Err(self.expected("`function` after `pure`"));
                }
                ClassKind::Function
            }
            TokenKind::Keyword(Keyword::Connector) => ClassKind::Connector,
            TokenKind::Keyword(Keyword::Operator) => {
                return Err(Diagnostic::unsupported("operator", span))
            }
            TokenKind::Keyword(Keyword::Expandable) => {
                return Err(Diagnostic::unsupported("expandable", span))
            }
            TokenKind::Keyword(Keyword::Impure) => {
                return Err(Diagnostic::unsupported("impure", span))
            }
            _ => {
                return Err(self.expected_with_note(
                    what,
                    "a class definition starts with `model`, `block`, `function`, `record`, \
                     `type`, `package` or `class`",
                ))
            }
        };
        self.bump();
        Ok(kind)
    }

    fn class_specifier(
        &mut self,
        kind: ClassKind,
        start: Span,
        partial: bool,
        encapsulated: bool,
        is_final: bool,
        visibility: Visibility,
    ) -> PResult<ClassDef> {
        if self.at_keyword(Keyword::Extends) {
            return Err(Diagnostic::unsupported("class extends", self.span()));
        }
        let name = self.ident(&format!("a name for the {}", kind.keyword()))?;
        let (description, body) = if self.eat(&TokenKind::Equals) {
            self.short_class()?
        } else {
            let description = self.string_comment()?;
            let body = self.composition(kind, &name)?;
            self.end_name(&name)?;
            (description, body)
        };
        let span = start.to(Span::at(self.prev_end()));
        Ok(ClassDef {
            kind,
            name,
            partial,
            encapsulated,
            is_final,
            replaceable: false,
            constraint: None,
            expandable: false,
            visibility,
            description,
            body,
            span,
        })
    }

    /// The name after `end`, which must repeat the class name.
    fn end_name(&mut self, class: &Ident) -> PResult<()> {
        let TokenKind::Ident(text) = self.kind().clone() else {
            return Err(self.expected(&format!("the class name `{}` after `end`", class.text)));
        };
        let span = self.bump().span;
        if text == class.text {
            return Ok(());
        }
        let line = self.file.location(class.span.start).line;
        Err(Diagnostic::error(
            format!("expected `end {};`, found `end {text}`", class.text),
            span,
        )
        .with_label(format!("expected `{}`", class.text))
        .with_note(format!(
            "the end name must repeat the name of the class `{}` defined at line {line}",
            class.text
        )))
    }

    /// After `type Name =`: `base-type [(modification)] comment`; the description and body.
    /// An `input` or `output` prefix, if one is next (and read).
    fn causality_prefix(&mut self) -> Option<Causality> {
        let causality = match self.kind() {
            TokenKind::Keyword(Keyword::Input) => Some(Causality::Input),
            TokenKind::Keyword(Keyword::Output) => Some(Causality::Output),
            _ => None,
        };
        if causality.is_some() {
            self.bump();
        }
        causality
    }

    /// `enumeration "(" literal {"," literal} ")" comment` (read at `enumeration`), each
    /// literal `IDENT [description]`.
    fn enumeration(&mut self) -> PResult<(Option<String>, ClassBody)> {
        self.bump(); // `enumeration`
        let open = self.expect(&TokenKind::LParen, "after `enumeration`")?;
        self.enter(open)?;
        if self.at(&TokenKind::Colon) {
            return Err(Diagnostic::unsupported("enumeration(:)", self.span()));
        }
        let mut literals = Vec::new();
        if !self.at(&TokenKind::RParen) {
            loop {
                let literal = self.ident("an enumeration literal")?;
                let description = self.string_comment()?;
                self.annotation()?;
                literals.push((literal, description));
                if !self.eat(&TokenKind::Comma) {
                    break;
                }
            }
        }
        self.expect(&TokenKind::RParen, "to close the enumeration's literals")?;
        self.leave();
        let (description, annotation) = self.comment()?;
        Ok((description, ClassBody::Enumeration { literals, annotation }))
    }

    fn short_class(&mut self) -> PResult<(Option<String>, ClassBody)> {
        let span = self.span();
        match self.kind() {
            TokenKind::Keyword(Keyword::Enumeration) => return self.enumeration(),
            TokenKind::Keyword(Keyword::Der) => {
                return Err(Diagnostic::unsupported(
                    "der in a short class definition",
                    span,
                ))
            }
            _ => {}
        }
        let causality = self.causality_prefix();
        let base = self.name("the base class after `=`")?;
        let dimensions = self.subscripts()?;
        let modification = if self.at(&TokenKind::LParen) {
            let start = self.span();
            let arguments = self.class_modification()?;
            Some(Modification {
                arguments,
                binding: None,
                span: start.to(Span::at(self.prev_end())),
            })
        } else {
            None
        };
        let (description, annotation) = self.comment()?;
        Ok((
            description,
            ClassBody::Short {
                causality,
                base,
                dimensions,
                modification,
                annotation,
            },
        ))
    }

    /// The body of a long class definition, up to (not including) its `end`.
    fn composition(&mut self, kind: ClassKind, name: &Ident) -> PResult<ClassBody> {
        let mut elements = Vec::new();
        let mut equations = Vec::new();
        let mut initial_equations = Vec::new();
        let mut algorithms: Vec<Algorithm> = Vec::new();
        let mut initial_algorithms: Vec<Algorithm> = Vec::new();
        let mut annotation: Option<Modification> = None;
        let mut section = Section::Elements(Visibility::Public);
        loop {
            let span = self.span();
            match self.kind() {
                TokenKind::Keyword(Keyword::End) => break,
                TokenKind::Eof | TokenKind::Error(_) => {
                    let line = self.file.location(name.span.start).line;
                    let what = format!("`end {};`", name.text);
                    return Err(self.expected_with_note(
                        &what,
                        format!(
                            "the {} `{}` begins at line {line}",
                            kind.keyword(),
                            name.text
                        ),
                    ));
                }
                TokenKind::Keyword(Keyword::Public) => {
                    self.bump();
                    section = Section::Elements(Visibility::Public);
                }
                TokenKind::Keyword(Keyword::Protected) => {
                    self.bump();
                    section = Section::Elements(Visibility::Protected);
                }
                TokenKind::Keyword(Keyword::Equation) => {
                    self.bump();
                    section = Section::Equations { initial: false };
                }
                TokenKind::Keyword(Keyword::Initial)
                    if self.nth_is_keyword(1, Keyword::Equation) =>
                {
                    self.bump();
                    self.bump();
                    section = Section::Equations { initial: true };
                }
                TokenKind::Keyword(Keyword::Algorithm) => {
                    self.bump();
                    section = Section::Algorithm { initial: false };
                    algorithms.push(Algorithm {
                        statements: Vec::new(),
                        span,
                    });
                }
                TokenKind::Keyword(Keyword::Initial)
                    if self.nth_is_keyword(1, Keyword::Algorithm) =>
                {
                    self.bump();
                    self.bump();
                    section = Section::Algorithm { initial: true };
                    initial_algorithms.push(Algorithm {
                        statements: Vec::new(),
                        span,
                    });
                }
                TokenKind::Keyword(Keyword::External) => {
                    return Err(Diagnostic::unsupported("external functions", span));
                }
                TokenKind::Keyword(Keyword::Annotation) => {
                    let parsed = self.annotation()?;
                    self.expect(&TokenKind::Semicolon, "after the class annotation")?;
                    if let Some(first) = &annotation {
                        let line = self.file.location(first.span.start).line;
                        return Err(Diagnostic::error(
                            format!("a second annotation for the class `{}`", name.text),
                            parsed.map_or(span, |a| a.span),
                        )
                        .with_label("expected one class annotation")
                        .with_note(format!(
                            "the first class annotation is at line {line}; merge the two"
                        )));
                    }
                    annotation = parsed;
                }
                _ => match section {
                    Section::Elements(visibility) => {
                        self.element(visibility, &mut elements)?;
                        let context = match elements.last() {
                            Some(Element::Component(_)) => {
                                "after the component declaration".to_string()
                            }
                            Some(Element::Extends { .. }) => "after the extends clause".to_string(),
                            Some(Element::Class(class)) => {
                                format!("after the definition of `{}`", class.name.text)
                            }
                            Some(Element::Import { .. }) => "after the import".to_string(),
                            None => "after the element".to_string(),
                        };
                        self.expect(&TokenKind::Semicolon, &context)?;
                    }
                    Section::Equations { initial } => {
                        let equation = self.equation()?;
                        if initial {
                            &mut initial_equations
                        } else {
                            &mut equations
                        }
                        .push(equation);
                    }
                    Section::Algorithm { initial } => {
                        let statement = self.statement()?;
                        let list = if initial {
                            &mut initial_algorithms
                        } else {
                            &mut algorithms
                        };
                        if let Some(algorithm) = list.last_mut() {
                            algorithm.span = algorithm.span.to(statement.span());
                            algorithm.statements.push(statement);
                        }
                    }
                },
            }
        }
        self.bump(); // `end`
        Ok(ClassBody::Long {
            elements,
            equations,
            initial_equations,
            algorithms,
            initial_algorithms,
            annotation,
        })
    }

    // ----- elements ----------------------------------------------------------------------

    /// One element (without its `;`), appended to `elements`: a declaration of one or more
    /// components, an `extends` clause or a nested class.
    fn element(&mut self, visibility: Visibility, elements: &mut Vec<Element>) -> PResult<()> {
        let start = self.span();
        let mut is_final = false;
        loop {
            let span = self.span();
            match self.kind() {
                TokenKind::Keyword(Keyword::Replaceable) => {
                    self.bump();
                    return self.replaceable_element(is_final, visibility, elements);
                }
                TokenKind::Keyword(Keyword::Final) => {
                    if is_final {
                        return Err(Diagnostic::error("duplicate prefix `final`", span)
                            .with_label("already given"));
                    }
                    // `final` before a class definition belongs to the class.
                    if self.nth_starts_class(1) {
                        let class = self.class_definition(visibility, "a class definition")?;
                        elements.push(Element::Class(class));
                        return Ok(());
                    }
                    self.bump();
                    is_final = true;
                }
                TokenKind::Keyword(Keyword::Redeclare) => {
                    return Err(Diagnostic::unsupported("redeclare", span))
                }
                TokenKind::Keyword(Keyword::Inner) => {
                    return Err(Diagnostic::unsupported("inner", span))
                }
                TokenKind::Keyword(Keyword::Outer) => {
                    return Err(Diagnostic::unsupported("outer", span))
                }
                _ => break,
            }
        }
        let span = self.span();
        match self.kind() {
            TokenKind::Keyword(Keyword::Import) => {
                let start = self.bump().span; // `import`
                let named = matches!(self.kind(), TokenKind::Ident(_)) && self.nth(1).kind == TokenKind::Equals;
                let alias = if named {
                    let alias = self.ident("the name the import gives")?;
                    self.bump(); // `=`
                    Some(alias)
                } else {
                    None
                };
                let name = self.name("the imported class or constant")?;
                if matches!(self.kind(), TokenKind::Dot | TokenKind::DotStar | TokenKind::LBrace) || self.at(&TokenKind::Star) {
                    return Err(Diagnostic::unsupported("unqualified and multiple imports (`import A.*`, `import A.{b, c}`)", start.to(self.span())));
                }
                let alias = alias.unwrap_or_else(|| name.parts.last().expect("a name has a part").clone());
                let span = start.to(name.span);
                self.comment()?;
                elements.push(Element::Import { alias, name, span });
                Ok(())
            }
            TokenKind::Keyword(Keyword::Stream) => Err(Diagnostic::unsupported("stream", span)),
            TokenKind::Keyword(Keyword::Extends) => {
                if is_final {
                    return Err(Diagnostic::error("`final` cannot prefix `extends`", start)
                        .with_label("remove this `final`"));
                }
                let extends = self.extends_clause(visibility)?;
                elements.push(extends);
                Ok(())
            }
            _ if self.nth_starts_class(0) => {
                let class = self.class_definition(visibility, "a class definition")?;
                elements.push(Element::Class(class));
                Ok(())
            }
            TokenKind::Keyword(
                Keyword::Flow
                | Keyword::Parameter
                | Keyword::Constant
                | Keyword::Discrete
                | Keyword::Input
                | Keyword::Output,
            )
            | TokenKind::Ident(_)
            | TokenKind::Dot => self.component_clause(is_final, visibility, elements),
            _ => Err(self.expected(
                "a declaration (a component, `extends` or a class definition) or a section keyword",
            )),
        }
    }

    /// After `replaceable`: a class definition or a component clause, marked replaceable, and
    /// its constraining clause `constrainedby Name [(modification)] comment`, read and not kept
    /// (moc checks a redeclaration by the model it gives, not by the constraint).
    fn replaceable_element(&mut self, is_final: bool, visibility: Visibility, elements: &mut Vec<Element>) -> PResult<()> {
        let from = elements.len();
        if self.nth_starts_class(0) {
            let mut class = self.class_definition(visibility, "a class definition")?;
            class.replaceable = true;
            class.is_final |= is_final;
            elements.push(Element::Class(class));
        } else {
            self.component_clause(is_final, visibility, elements)?;
            for e in &mut elements[from..] {
                if let Element::Component(c) = e {
                    c.prefixes.replaceable = true;
                }
            }
        }
        if self.eat_keyword(Keyword::Constrainedby) {
            let constraint = self.name("the constraining class after `constrainedby`")?;
            if self.at(&TokenKind::LParen) {
                self.class_modification()?;
            }
            self.comment()?;
            for e in &mut elements[from..] {
                match e {
                    Element::Class(c) => c.constraint = Some(constraint.clone()),
                    Element::Component(c) => c.constraint = Some(constraint.clone()),
                    _ => {}
                }
            }
        }
        Ok(())
    }

    /// Whether the token `n` ahead starts a class definition (after an element's `final`).
    fn nth_starts_class(&self, n: usize) -> bool {
        matches!(
            self.nth(n).kind,
            TokenKind::Keyword(
                Keyword::Encapsulated
                    | Keyword::Partial
                    | Keyword::Model
                    | Keyword::Class
                    | Keyword::Block
                    | Keyword::Function
                    | Keyword::Record
                    | Keyword::Type
                    | Keyword::Package
                    | Keyword::Pure
                    | Keyword::Impure
                    | Keyword::Connector
                    | Keyword::Operator
                    | Keyword::Expandable
            )
        )
    }

    fn extends_clause(&mut self, visibility: Visibility) -> PResult<Element> {
        let start = self.bump().span; // `extends`
        let base = self.name("the name of a class after `extends`")?;
        if self.at(&TokenKind::LBracket) {
            return Err(Diagnostic::unsupported("arrays", self.balanced_span()));
        }
        let modification = if self.at(&TokenKind::LParen) {
            let from = self.span();
            let arguments = self.class_modification()?;
            Some(Modification {
                arguments,
                binding: None,
                span: from.to(Span::at(self.prev_end())),
            })
        } else {
            None
        };
        let annotation = self.annotation()?;
        Ok(Element::Extends {
            base,
            modification,
            annotation,
            visibility,
            span: start.to(Span::at(self.prev_end())),
        })
    }

    /// `[parameter|constant|discrete] [input|output] Type name [modification] comment
    /// { "," name … }`.
    fn component_clause(
        &mut self,
        is_final: bool,
        visibility: Visibility,
        elements: &mut Vec<Element>,
    ) -> PResult<()> {
        let flow = self.eat_keyword(Keyword::Flow);
        let variability = match self.kind() {
            TokenKind::Keyword(Keyword::Parameter) => Some(Variability::Parameter),
            TokenKind::Keyword(Keyword::Constant) => Some(Variability::Constant),
            TokenKind::Keyword(Keyword::Discrete) => Some(Variability::Discrete),
            _ => None,
        };
        if variability.is_some() {
            self.bump();
        }
        let causality = self.causality_prefix();
        if let TokenKind::Keyword(
            Keyword::Parameter
            | Keyword::Constant
            | Keyword::Discrete
            | Keyword::Flow
            | Keyword::Stream,
        ) = self.kind()
        {
            return Err(self.expected("the type of the component").with_note(
                "prefixes go in the order `flow`/`stream`, then `parameter`/`constant`/`discrete`, \
                 then `input`/`output`",
            ));
        }
        let type_name = self.name("the type of the component")?;
        let type_dimensions = self.subscripts()?;
        let prefixes = Prefixes {
            flow,
            variability,
            causality,
            is_final,
            visibility,
            replaceable: false,
        };
        loop {
            let name = match self.kind() {
                TokenKind::Ident(_) => self.ident("a component name")?,
                _ => {
                    let what = format!("a component name after the type `{type_name}`");
                    let mut d = self.expected(&what);
                    if matches!(self.kind(), TokenKind::Equals | TokenKind::LParen)
                        && type_name.parts.len() == 1
                    {
                        d = d.with_note("equations go after the keyword `equation`");
                    }
                    return Err(d);
                }
            };
            let mut dimensions = self.subscripts()?;
            dimensions.extend(type_dimensions.iter().cloned());
            let modification = self.modification()?;
            let condition = if self.eat_keyword(Keyword::If) { Some(self.expression()?) } else { None };
            let (description, annotation) = self.comment()?;
            let span = name.span.to(Span::at(self.prev_end()));
            elements.push(Element::Component(ComponentDecl {
                prefixes,
                type_name: type_name.clone(),
                name,
                dimensions,
                modification,
                condition,
                constraint: None,
                description,
                annotation,
                span,
            }));
            if !self.eat(&TokenKind::Comma) {
                return Ok(());
            }
        }
    }

    // ----- modifications -----------------------------------------------------------------

    /// `class-modification ["=" expression] | "=" expression | ":=" expression`, if one
    /// follows; `:=` (the declaration assignment of functions) binds like `=`.
    fn modification(&mut self) -> PResult<Option<Modification>> {
        let start = self.span();
        let arguments = match self.kind() {
            TokenKind::LParen => self.class_modification()?,
            TokenKind::Equals => Vec::new(),
            TokenKind::Assign => {
                self.bump();
                let value = self.expression()?;
                return Ok(Some(Modification { arguments: Vec::new(), binding: Some(value), span: start.to(Span::at(self.prev_end())) }));
            }
            _ => return Ok(None),
        };
        let binding = if self.eat(&TokenKind::Equals) {
            Some(self.expression()?)
        } else {
            None
        };
        Ok(Some(Modification {
            arguments,
            binding,
            span: start.to(Span::at(self.prev_end())),
        }))
    }

    /// `"(" [argument {"," argument}] ")"`.
    fn class_modification(&mut self) -> PResult<Vec<Argument>> {
        let open = self.expect(&TokenKind::LParen, "to start the modification")?;
        self.enter(open)?;
        let mut arguments = Vec::new();
        if !self.eat(&TokenKind::RParen) {
            loop {
                arguments.push(self.argument()?);
                if self.eat(&TokenKind::RParen) {
                    break;
                }
                if !self.eat(&TokenKind::Comma) {
                    return Err(self.expected("`,` or `)` in the modification"));
                }
            }
        }
        self.leave();
        Ok(undot(arguments))
    }

    /// `[final] name [modification] string-comment`.
    fn argument(&mut self) -> PResult<Argument> {
        let start = self.span();
        let mut each = self.eat_keyword(Keyword::Each);
        if self.eat_keyword(Keyword::Redeclare) {
            return self.redeclaration(start, each);
        }
        if let TokenKind::Keyword(Keyword::Replaceable) = self.kind() {
            return Err(Diagnostic::unsupported("replaceable", start));
        }
        let is_final = self.eat_keyword(Keyword::Final);
        each |= self.eat_keyword(Keyword::Each);
        if let TokenKind::Keyword(k @ (Keyword::Each | Keyword::Redeclare | Keyword::Replaceable)) =
            self.kind()
        {
            return Err(Diagnostic::unsupported(k.text(), self.span()));
        }
        let path = self.name("the name of a modified element")?;
        if self.at(&TokenKind::LBracket) {
            return Err(Diagnostic::unsupported("arrays", self.balanced_span()));
        }
        let modification = self.modification()?;
        let description = self.string_comment()?;
        Ok(Argument {
            each,
            redeclared: None,
            is_final,
            path,
            modification,
            description,
            span: start.to(Span::at(self.prev_end())),
        })
    }

    /// After `redeclare` in a modification: `[each] [final] [replaceable]` and a class
    /// definition (`model M = N(…)`) or one component (`Type c(…)`).
    fn redeclaration(&mut self, start: Span, mut each: bool) -> PResult<Argument> {
        each |= self.eat_keyword(Keyword::Each);
        let is_final = self.eat_keyword(Keyword::Final);
        let replaceable = self.eat_keyword(Keyword::Replaceable);
        let element = if self.nth_starts_class(0) {
            let mut class = self.class_definition(Visibility::Public, "the redeclared class")?;
            class.replaceable = replaceable;
            Element::Class(class)
        } else {
            let mut declared = Vec::new();
            self.component_clause(is_final, Visibility::Public, &mut declared)?;
            let [Element::Component(mut c)] = <[Element; 1]>::try_from(declared).map_err(|_| {
                Diagnostic::error("a redeclaration declares one component", start.to(Span::at(self.prev_end())))
            })?
            else {
                unreachable!("component_clause declares components")
            };
            c.prefixes.replaceable = replaceable;
            Element::Component(c)
        };
        if self.eat_keyword(Keyword::Constrainedby) {
            self.name("the constraining class after `constrainedby`")?;
            if self.at(&TokenKind::LParen) {
                self.class_modification()?;
            }
        }
        let name = match &element {
            Element::Class(c) => c.name.clone(),
            Element::Component(c) => c.name.clone(),
            _ => unreachable!("a class or a component"),
        };
        let span = start.to(Span::at(self.prev_end()));
        Ok(Argument {
            each,
            redeclared: Some(Box::new(element)),
            is_final,
            path: Name { span: name.span, parts: vec![name] },
            modification: None,
            description: None,
            span,
        })
    }
}

/// `c.x(start = 1) = 2` as `c(x(start = 1) = 2)`, the dotted arguments of one element joined
/// into one (with an undotted argument of that element, if there is one): a modification's
/// tree follows the elements it modifies.
fn undot(arguments: Vec<Argument>) -> Vec<Argument> {
    if arguments.iter().all(|a| a.path.parts.len() == 1) {
        return arguments;
    }
    let mut out: Vec<Argument> = Vec::with_capacity(arguments.len());
    for mut a in arguments {
        if a.path.parts.len() == 1 || a.redeclared.is_some() {
            out.push(a);
            continue;
        }
        let first = a.path.parts.remove(0);
        a.path.span = a.path.parts[0].span.to(a.path.parts[a.path.parts.len() - 1].span);
        let span = a.span;
        // Join with an earlier argument of the same element without a value of its own.
        if let Some(host) = out.iter_mut().find(|h| h.path.is(&first.text) && h.redeclared.is_none() && h.modification.as_ref().is_none_or(|m| m.binding.is_none())) {
            let m = host.modification.get_or_insert_with(|| Modification { arguments: Vec::new(), binding: None, span });
            m.arguments.push(a);
            m.arguments = undot(std::mem::take(&mut m.arguments));
            continue;
        }
        out.push(Argument {
            each: false,
            redeclared: None,
            is_final: false,
            path: Name { span: first.span, parts: vec![first] },
            modification: Some(Modification { arguments: undot(vec![a]), binding: None, span }),
            description: None,
            span,
        });
    }
    out
}
