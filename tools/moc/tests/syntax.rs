//! Tests of the front end (`moc::syntax`):
//! - small constructs parsed and compared with the AST written out by hand;
//! - golden ASTs (`{:#?}`) of larger fixtures, tests/syntax/*.mo → *.ast;
//! - precedence and associativity, printed as s-expressions;
//! - spans, lines and columns; diagnostic rendering;
//! - the error corpus, tests/syntax/errors/*.mo → *.expected (message and location);
//! - no panic, no stack overflow on deep nesting, pseudo-random token soups and mutated
//!   fixtures; printed expressions parse back to the same tree.
//!
//! `MOC_BLESS=1 cargo test -p moc --test syntax` rewrites the golden files; review the diff.

use std::fs;
use std::path::{Path, PathBuf};

use moc::syntax::ast::*;
use moc::syntax::{parse, parse_expression, Diagnostic, Location, SourceFile, MAX_NESTING};

// ----- helpers -------------------------------------------------------------------------------

fn source(text: &str) -> SourceFile {
    SourceFile::new("test.mo", text)
}

fn ok(text: &str) -> StoredDefinition {
    let file = source(text);
    parse(&file).unwrap_or_else(|d| panic!("{}", d.render(&file)))
}

fn err(text: &str) -> Diagnostic {
    match parse(&source(text)) {
        Ok(def) => panic!("parsed, expected an error: {def:?}"),
        Err(d) => d,
    }
}

fn expr(text: &str) -> Expr {
    let file = source(text);
    parse_expression(&file).unwrap_or_else(|d| panic!("{}", d.render(&file)))
}

fn expr_err(text: &str) -> Diagnostic {
    match parse_expression(&source(text)) {
        Ok(e) => panic!("parsed, expected an error: {e:?}"),
        Err(d) => d,
    }
}

/// The span of the `nth` (0-based) occurrence of `needle` in `text`.
fn span(text: &str, needle: &str, nth: usize) -> Span {
    let start = text
        .match_indices(needle)
        .nth(nth)
        .unwrap_or_else(|| panic!("no occurrence {nth} of {needle:?}"))
        .0;
    Span::new(start as u32, (start + needle.len()) as u32)
}

fn ident(text: &str, needle: &str, nth: usize) -> Ident {
    Ident { text: needle.to_string(), span: span(text, needle, nth) }
}

fn name(text: &str, needle: &str, nth: usize) -> Name {
    let whole = span(text, needle, nth);
    let mut parts = Vec::new();
    let mut offset = whole.start;
    for part in needle.split('.') {
        let len = part.len() as u32;
        parts.push(Ident { text: part.to_string(), span: Span::new(offset, offset + len) });
        offset += len + 1;
    }
    Name { parts, span: whole }
}

fn e(kind: ExprKind, span: Span) -> Expr {
    Expr { kind, span }
}

/// An expression as an s-expression without spans: `(+ a (* b c))`.
fn sexpr(expr: &Expr) -> String {
    match &expr.kind {
        ExprKind::Real(r) => format!("{r:?}"),
        ExprKind::Integer(i) => i.to_string(),
        ExprKind::Boolean(b) => b.to_string(),
        ExprKind::String(s) => format!("{s:?}"),
        ExprKind::Ref(n) => n.to_string(),
        ExprKind::Time => "time".to_string(),
        ExprKind::Call { function, args, named } => {
            let mut out = format!("(call {function}");
            for a in args {
                out += &format!(" {}", sexpr(a));
            }
            for (n, a) in named {
                out += &format!(" {}={}", n.text, sexpr(a));
            }
            out + ")"
        }
        ExprKind::Unary { op, operand } => {
            let op = match op {
                UnaryOp::Neg => "neg",
                UnaryOp::Plus => "pos",
                UnaryOp::Not => "not",
            };
            format!("({op} {})", sexpr(operand))
        }
        ExprKind::Binary { op, lhs, rhs } => {
            format!("({} {} {})", op.symbol(), sexpr(lhs), sexpr(rhs))
        }
        ExprKind::If { branches, otherwise } => {
            let mut out = "(if".to_string();
            for (c, v) in branches {
                out += &format!(" {} {}", sexpr(c), sexpr(v));
            }
            out + &format!(" {})", sexpr(otherwise))
        }
        ExprKind::Array(items) => {
            let items: Vec<String> = items.iter().map(sexpr).collect();
            format!("{{{}}}", items.join(" "))
        }
        ExprKind::Matrix(rows) => {
            let rows: Vec<String> =
                rows.iter().map(|r| r.iter().map(sexpr).collect::<Vec<_>>().join(" ")).collect();
            format!("[{}]", rows.join("; "))
        }
        ExprKind::Indexed(r) => format!("(index {r})"),
        ExprKind::End => "end".to_string(),
        ExprKind::Range { start, step, stop } => match step {
            Some(step) => format!("(: {} {} {})", sexpr(start), sexpr(step), sexpr(stop)),
            None => format!("(: {} {})", sexpr(start), sexpr(stop)),
        },
        ExprKind::Comprehension { body, indices } => {
            let indices: Vec<String> = indices.iter().map(|i| format!("{} {}", i.index.text, i.range.as_ref().map_or(String::new(), sexpr))).collect();
            format!("(for {} {})", sexpr(body), indices.join(" "))
        }
    }
}

fn fixtures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/syntax")
}

fn bless() -> bool {
    std::env::var_os("MOC_BLESS").is_some()
}

/// The `.mo` files of a directory, sorted.
fn mo_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "mo"))
        .collect();
    files.sort();
    files
}

/// A small xorshift64 generator: deterministic pseudo-random numbers without a dependency.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }
}

// ----- small constructs against hand-written ASTs --------------------------------------------

#[test]
fn short_class_definition() {
    let t = r#"type Length = Real(unit = "m", min = 0) "Length in metres";"#;
    let def = ok(t);
    let expected = StoredDefinition {
        within: None,
        classes: vec![ClassDef {
            kind: ClassKind::Type,
            name: ident(t, "Length", 0),
            partial: false,
            encapsulated: false,
            is_final: false,
            replaceable: false,
            constraint: None,
            expandable: false,
            visibility: Visibility::Public,
            description: Some("Length in metres".into()),
            body: ClassBody::Short {
                dimensions: Vec::new(),
                causality: None,
                base: name(t, "Real", 0),
                modification: Some(Modification {
                    arguments: vec![
                        Argument {
                        each: false,
                        redeclared: None,
                            is_final: false,
                            path: name(t, "unit", 0),
                            modification: Some(Modification {
                                arguments: vec![],
                                binding: Some(e(ExprKind::String("m".into()), span(t, "\"m\"", 0))),
                                span: span(t, "= \"m\"", 0),
                            }),
                            description: None,
                            span: span(t, "unit = \"m\"", 0),
                        },
                        Argument {
                        each: false,
                        redeclared: None,
                            is_final: false,
                            path: name(t, "min", 0),
                            modification: Some(Modification {
                                arguments: vec![],
                                binding: Some(e(ExprKind::Integer(0), span(t, "0", 0))),
                                span: span(t, "= 0", 0),
                            }),
                            description: None,
                            span: span(t, "min = 0", 0),
                        },
                    ],
                    binding: None,
                    span: span(t, "(unit = \"m\", min = 0)", 0),
                }),
                annotation: None,
            },
            span: span(t, &t[..t.len() - 1], 0),
        }],
    };
    assert_eq!(def, expected);
}

#[test]
fn one_declaration_of_several_components() {
    let t = "within Lib;\nmodel M\n  parameter Real x, y(start = 1) = 2 \"why\";\nprotected\n  Real z;\nend M;";
    let def = ok(t);
    assert_eq!(def.within, Some(name(t, "Lib", 0)));
    let ClassBody::Long { elements, equations, annotation, .. } = &def.classes[0].body else {
        panic!("long form expected")
    };
    assert!(equations.is_empty() && annotation.is_none());
    let parameter = Prefixes {
        flow: false,
        variability: Some(Variability::Parameter),
        causality: None,
        is_final: false,
        visibility: Visibility::Public,
        replaceable: false,
    };
    let expected = vec![
        Element::Component(ComponentDecl {
            dimensions: Vec::new(),
            condition: None,
            constraint: None,
            prefixes: parameter,
            type_name: name(t, "Real", 0),
            name: ident(t, "x", 0),
            modification: None,
            description: None,
            annotation: None,
            span: span(t, "x", 0),
        }),
        Element::Component(ComponentDecl {
            dimensions: Vec::new(),
            condition: None,
            constraint: None,
            prefixes: parameter,
            type_name: name(t, "Real", 0),
            name: ident(t, "y", 0),
            modification: Some(Modification {
                arguments: vec![Argument {
                        each: false,
                        redeclared: None,
                    is_final: false,
                    path: name(t, "start", 0),
                    modification: Some(Modification {
                        arguments: vec![],
                        binding: Some(e(ExprKind::Integer(1), span(t, "1", 0))),
                        span: span(t, "= 1", 0),
                    }),
                    description: None,
                    span: span(t, "start = 1", 0),
                }],
                binding: Some(e(ExprKind::Integer(2), span(t, "2", 0))),
                span: span(t, "(start = 1) = 2", 0),
            }),
            description: Some("why".into()),
            annotation: None,
            span: span(t, "y(start = 1) = 2 \"why\"", 0),
        }),
        Element::Component(ComponentDecl {
            dimensions: Vec::new(),
            condition: None,
            constraint: None,
            prefixes: Prefixes { visibility: Visibility::Protected, ..Prefixes::default() },
            type_name: name(t, "Real", 1),
            name: ident(t, "z", 0),
            modification: None,
            description: None,
            annotation: None,
            span: span(t, "z", 0),
        }),
    ];
    assert_eq!(elements, &expected);
    assert_eq!(def.classes[0].name.text, "M");
    assert_eq!(def.classes[0].span, span(t, &t[12..t.len() - 1], 0));
}

#[test]
fn extends_with_a_modification() {
    let t = "model M\n  extends Base(final k = 2) annotation(x = 1);\nend M;";
    let def = ok(t);
    let ClassBody::Long { elements, .. } = &def.classes[0].body else { panic!() };
    let expected = Element::Extends {
        base: name(t, "Base", 0),
        modification: Some(Modification {
            arguments: vec![Argument {
                        each: false,
                        redeclared: None,
                is_final: true,
                path: name(t, "k", 0),
                modification: Some(Modification {
                    arguments: vec![],
                    binding: Some(e(ExprKind::Integer(2), span(t, "2", 0))),
                    span: span(t, "= 2", 0),
                }),
                description: None,
                span: span(t, "final k = 2", 0),
            }],
            binding: None,
            span: span(t, "(final k = 2)", 0),
        }),
        annotation: Some(Modification {
            arguments: vec![Argument {
                        each: false,
                        redeclared: None,
                is_final: false,
                path: name(t, "x", 1),
                modification: Some(Modification {
                    arguments: vec![],
                    binding: Some(e(ExprKind::Integer(1), span(t, "1", 0))),
                    span: span(t, "= 1", 0),
                }),
                description: None,
                span: span(t, "x = 1", 0),
            }],
            binding: None,
            span: span(t, "annotation(x = 1)", 0),
        }),
        visibility: Visibility::Public,
        span: span(t, "extends Base(final k = 2) annotation(x = 1)", 0),
    };
    assert_eq!(elements, &vec![expected]);
}

#[test]
fn simple_and_if_equations() {
    let t = "model M\nequation\n  der(xv) = -xv \"decay\";\n  if cond then yv = 1; else yv = 2; end if;\nend M;";
    let def = ok(t);
    let ClassBody::Long { equations, .. } = &def.classes[0].body else { panic!() };
    let xv = |nth| e(ExprKind::Ref(name(t, "xv", nth)), span(t, "xv", nth));
    let yv_eq = |value: &str, nth| Equation::Simple {
        lhs: e(ExprKind::Ref(name(t, "yv", nth)), span(t, "yv", nth)),
        rhs: e(ExprKind::Integer(value.parse().unwrap()), span(t, value, 0)),
        description: None,
        annotation: None,
        span: span(t, &format!("yv = {value}"), 0),
    };
    let expected = vec![
        Equation::Simple {
            lhs: e(
                ExprKind::Call { function: name(t, "der", 0), args: vec![xv(0)], named: vec![] },
                span(t, "der(xv)", 0),
            ),
            rhs: e(
                ExprKind::Unary { op: UnaryOp::Neg, operand: Box::new(xv(1)) },
                span(t, "-xv", 0),
            ),
            description: Some("decay".into()),
            annotation: None,
            span: span(t, "der(xv) = -xv", 0),
        },
        Equation::If {
            branches: vec![(
                e(ExprKind::Ref(name(t, "cond", 0)), span(t, "cond", 0)),
                vec![yv_eq("1", 0)],
            )],
            otherwise: vec![yv_eq("2", 1)],
            description: None,
            annotation: None,
            span: span(t, "if cond then yv = 1; else yv = 2; end if", 0),
        },
    ];
    assert_eq!(equations, &expected);
}

#[test]
fn for_loop_with_a_step() {
    let t = "function f\nalgorithm\n  for k in 10:-2:1 loop\n    s := k;\n  end for;\nend f;";
    let def = ok(t);
    let ClassBody::Long { algorithms, .. } = &def.classes[0].body else { panic!() };
    let expected = Statement::For {
        indices: vec![ForIndex {
            index: ident(t, "k", 0),
            range: Some(e(
                ExprKind::Range {
                    start: Box::new(e(ExprKind::Integer(10), span(t, "10", 0))),
                    step: Some(Box::new(e(
                        ExprKind::Unary {
                            op: UnaryOp::Neg,
                            operand: Box::new(e(ExprKind::Integer(2), span(t, "2", 0))),
                        },
                        span(t, "-2", 0),
                    ))),
                    stop: Box::new(e(ExprKind::Integer(1), span(t, "1", 1))),
                },
                span(t, "10:-2:1", 0),
            )),
        }],
        body: vec![Statement::Assign {
            target: ComponentRef::plain(name(t, "s", 0)),
            value: e(ExprKind::Ref(name(t, "k", 1)), span(t, "k", 1)),
            span: span(t, "s := k", 0),
        }],
        span: span(t, "for k in 10:-2:1 loop\n    s := k;\n  end for", 0),
    };
    assert_eq!(algorithms.len(), 1);
    assert_eq!(algorithms[0].statements, vec![expected]);
    let whole = "algorithm\n  for k in 10:-2:1 loop\n    s := k;\n  end for";
    assert_eq!(algorithms[0].span, span(t, whole, 0));
}

#[test]
fn class_kinds_and_prefixes() {
    let def = ok("partial model A end A; class B end B; block C end C; record D end D; \
                  package E end E; function F end F; final encapsulated type G = Real;");
    let kinds: Vec<_> = def.classes.iter().map(|c| c.kind).collect();
    assert_eq!(
        kinds,
        [
            ClassKind::Model,
            ClassKind::Model,
            ClassKind::Block,
            ClassKind::Record,
            ClassKind::Package,
            ClassKind::Function,
            ClassKind::Type
        ]
    );
    assert!(def.classes[0].partial && !def.classes[1].partial);
    assert!(def.classes[6].is_final && def.classes[6].encapsulated);
    assert_eq!(ok("within; model A end A;").within, None);

    let def = ok("package P\n  final model N end N;\n  final parameter Real k = 1;\nend P;");
    let ClassBody::Long { elements, .. } = &def.classes[0].body else { panic!() };
    assert!(matches!(&elements[0], Element::Class(c) if c.is_final && c.name.text == "N"));
    assert!(matches!(&elements[1], Element::Component(c) if c.prefixes.is_final));
    assert!(err("model M final final Real x; end M;").message.contains("duplicate"));
}

#[test]
fn quoted_identifiers_keep_their_quotes() {
    let def = ok("model 'my model'\n  Real 'my var' = 1;\nend 'my model';");
    assert_eq!(def.classes[0].name.text, "'my model'");
    let ClassBody::Long { elements, .. } = &def.classes[0].body else { panic!() };
    let Element::Component(c) = &elements[0] else { panic!() };
    assert_eq!(c.name.text, "'my var'");
}

#[test]
fn class_annotation_and_experiment() {
    let def = ok("model M\nequation\nannotation(experiment(StopTime = 2, Interval = 1e-3));\nend M;");
    let annotation = def.classes[0].annotation().expect("class annotation");
    let experiment = annotation.argument("experiment").and_then(|a| a.modification.as_ref()).unwrap();
    let stop = experiment.argument("StopTime").and_then(Argument::binding).unwrap();
    assert_eq!(stop.kind, ExprKind::Integer(2));
    let interval = experiment.argument("Interval").and_then(Argument::binding).unwrap();
    assert_eq!(interval.kind, ExprKind::Real(1e-3));
}

// ----- golden ASTs -------------------------------------------------------------------------

#[test]
fn golden_asts() {
    let dir = fixtures_dir();
    let files = mo_files(&dir);
    assert!(files.len() >= 6, "fixtures missing in {}", dir.display());
    let mut failures = Vec::new();
    for path in files {
        let file = SourceFile::new(path.file_name().unwrap(), fs::read_to_string(&path).unwrap());
        let def = parse(&file).unwrap_or_else(|d| panic!("{}", d.render(&file)));
        let printed = format!("{def:#?}\n");
        let golden = path.with_extension("ast");
        if bless() {
            fs::write(&golden, &printed).unwrap();
        } else if fs::read_to_string(&golden).ok().as_deref() != Some(printed.as_str()) {
            failures.push(path.display().to_string());
        }
    }
    assert!(failures.is_empty(), "AST differs from the golden file (MOC_BLESS=1 to update): {failures:?}");
}

#[test]
fn the_tractor_example_parses() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/TractorEngine.mo");
    let Ok(text) = fs::read_to_string(&path) else { return };
    let file = SourceFile::new("TractorEngine.mo", text);
    let def = parse(&file).unwrap_or_else(|d| panic!("{}", d.render(&file)));
    assert_eq!(def.classes.len(), 1);
}

// ----- precedence and associativity --------------------------------------------------------

#[test]
fn precedence_and_associativity() {
    let cases = [
        ("a + b * c", "(+ a (* b c))"),
        ("a * b + c", "(+ (* a b) c)"),
        ("a - b - c", "(- (- a b) c)"),
        ("a / b * c", "(* (/ a b) c)"),
        ("a / b / c", "(/ (/ a b) c)"),
        ("a * b ^ c", "(* a (^ b c))"),
        ("-a ^ 2", "(neg (^ a 2))"),
        ("-a * b", "(neg (* a b))"),
        ("-a + b", "(+ (neg a) b)"),
        ("+a - b", "(- (pos a) b)"),
        ("a < -b", "(< a (neg b))"),
        ("(a ^ b) ^ c", "(^ (^ a b) c)"),
        ("a ^ (b ^ c)", "(^ a (^ b c))"),
        ("(a + b) * c", "(* (+ a b) c)"),
        ("a or b and c", "(or a (and b c))"),
        ("a and b or c", "(or (and a b) c)"),
        ("a or b or c", "(or (or a b) c)"),
        ("a and b and c", "(and (and a b) c)"),
        ("not a and b", "(and (not a) b)"),
        ("not a < b", "(not (< a b))"),
        ("not a + 1 == 2", "(not (== (+ a 1) 2))"),
        ("a + b < c * d and e <> f", "(and (< (+ a b) (* c d)) (<> e f))"),
        ("a <= b or a >= b", "(or (<= a b) (>= a b))"),
        ("a > b == true", "ERR"),
        ("if a then b else c", "(if a b c)"),
        ("if a then b elseif c then d else e + 1", "(if a b c d (+ e 1))"),
        ("if a then b else if c then d else e", "(if a b (if c d e))"),
        ("if a or b then 1 else 2", "(if (or a b) 1 2)"),
        ("2 * (if a then 1 else 2)", "(* 2 (if a 1 2))"),
        ("f(x, y = 2) ^ 2", "(^ (call f x y=2) 2)"),
        ("der(x) + time", "(+ (call der x) time)"),
        ("initial()", "(call initial)"),
        ("a.b.c * 2", "(* a.b.c 2)"),
        ("Modelica.Math.sin(x)", "(call Modelica.Math.sin x)"),
        ("\"a\" + \"b\"", "(+ \"a\" \"b\")"),
        ("1 - 2 + 3 * 4 / 5 ^ 6", "(+ (- 1 2) (/ (* 3 4) (^ 5 6)))"),
        ("1.5e3 + 1. + 2E-2", "(+ (+ 1500.0 1.0) 0.02)"),
    ];
    for (text, expected) in cases {
        if expected == "ERR" {
            expr_err(text);
        } else {
            assert_eq!(sexpr(&expr(text)), expected, "{text}");
        }
    }
}

#[test]
fn what_the_grammar_rejects() {
    for text in ["a ^ b ^ c", "a < b < c", "not not a", "a * -b", "a ^ -1", "a - -b", "1 + if a then 1 else 2", "a b", "()", "f(x"] {
        let d = expr_err(text);
        assert!(!d.message.is_empty(), "{text}");
    }
    assert!(expr_err("a ^ b ^ c").message.contains("`^`"));
    assert!(expr_err("a * -b").notes.iter().any(|n| n.contains("(-b)")));
}

#[test]
fn printed_expressions_parse_back() {
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    for _ in 0..2000 {
        let text = random_expression(&mut rng, 0);
        let first = expr(&text);
        let printed = first.to_string();
        let second = expr(&printed);
        assert_eq!(sexpr(&first), sexpr(&second), "{text} printed as {printed}");
        assert_eq!(second.to_string(), printed);
    }
}

/// A random valid expression of the subset, with redundant parentheses now and then.
fn random_expression(rng: &mut XorShift, depth: usize) -> String {
    let leaves = ["x", "y.z", "1", "2.5", "1e-3", "true", "time", "\"s\"", "der(x)", "f()"];
    if depth > 4 || rng.below(3) == 0 {
        return rng.pick(&leaves).to_string();
    }
    let a = random_expression(rng, depth + 1);
    let b = random_expression(rng, depth + 1);
    let paren = |s: String| format!("({s})");
    match rng.below(9) {
        0 => format!("{} {} {}", paren(a), rng.pick(&["+", "-", "*", "/", "^"]), paren(b)),
        1 => format!("{} {} {}", paren(a), rng.pick(&["or", "and"]), paren(b)),
        2 => format!("({a}) {} ({b})", rng.pick(&["<", "<=", ">", ">=", "==", "<>"])),
        3 => format!("not ({a})"),
        4 => format!("-({a}) + {}", paren(b)),
        5 => format!("if {a} then {b} else {}", random_expression(rng, depth + 1)),
        6 => format!("g({a}, k = {b})"),
        7 => format!("{} + {} - {}", paren(a), paren(b), paren(random_expression(rng, depth + 1))),
        _ => paren(a),
    }
}

// ----- spans, locations, rendering ---------------------------------------------------------

#[test]
fn expression_spans_cover_their_text() {
    let t = "f(a, b = 2) + (c * d)";
    let whole = expr(t);
    assert_eq!(whole.span, Span::new(0, t.len() as u32));
    let ExprKind::Binary { lhs, rhs, .. } = &whole.kind else { panic!() };
    assert_eq!(lhs.span, span(t, "f(a, b = 2)", 0));
    // Parentheses widen the span of the expression inside them.
    assert_eq!(rhs.span, span(t, "(c * d)", 0));
}

#[test]
fn locations_are_one_based_lines_and_character_columns() {
    let t = "model M\r\n  String s = \"\u{e9}\u{e9}\" + x;\r\nend M;";
    let file = source(t);
    ok(t);
    let x = span(t, "x", 0);
    assert_eq!(file.location(x.start), Location { line: 2, column: 21 });
    assert_eq!(file.location(span(t, "end", 0).start), Location { line: 3, column: 1 });
}

#[test]
fn error_locations_point_at_the_offending_token() {
    let t = "model M\n  Real x = 1 +;\nend M;";
    let file = source(t);
    let d = parse(&file).unwrap_err();
    assert_eq!(d.span, span(t, ";", 0));
    assert_eq!(file.location(d.span.start), Location { line: 2, column: 15 });
    // A missing `;` at the end of the file points right after the last token.
    let t = "model M\nend M";
    let file = source(t);
    let d = parse(&file).unwrap_err();
    assert_eq!(d.span, Span::at(t.len() as u32));
    assert_eq!(file.location(d.span.start), Location { line: 2, column: 6 });
}

#[test]
fn rendering_matches_rustc_layout() {
    let mut text = String::from("model M\n");
    for i in 0..9 {
        text += &format!("  Real x{i};\n");
    }
    text += "  Real y\n  equation\n  y = 1;\nend M;\n";
    let file = SourceFile::new("Model.mo", text);
    let d = parse(&file).unwrap_err();
    assert_eq!(
        d.render(&file),
        "error: expected `;` after the component declaration, found keyword `equation`\n\
         \x20 --> Model.mo:12:3\n\
         \x20  |\n\
         12 |   equation\n\
         \x20  |   ^^^^^^^^ expected `;`\n"
    );
}

#[test]
fn unsupported_constructs_render_with_a_note() {
    let file = SourceFile::new("c.mo", "model M\n  stream Real h;\nend M;\n");
    let d = parse(&file).unwrap_err();
    assert!(d.is_unsupported());
    assert_eq!(
        d.render(&file),
        "error: unsupported: stream\n --> c.mo:2:3\n  |\n2 |   stream Real h;\n  |   ^^^^^^\n  \
         = note: moc compiles a subset of Modelica; docs/language.md lists what it accepts\n"
    );
}

// ----- the error corpus ----------------------------------------------------------------------

/// Every tests/syntax/errors/NAME.mo fails to parse; the first two lines of the rendered
/// diagnostic (`error: …` and `--> NAME.mo:L:C`) are NAME.expected.
#[test]
fn error_corpus() {
    let dir = fixtures_dir().join("errors");
    let files = mo_files(&dir);
    let mut failures = Vec::new();
    for path in &files {
        let file_name = path.file_name().unwrap().to_string_lossy().to_string();
        let file = SourceFile::new(&file_name, fs::read_to_string(path).unwrap());
        let rendered = match parse(&file) {
            Ok(_) => {
                failures.push(format!("{file_name}: parsed without an error"));
                continue;
            }
            Err(d) => d.render(&file),
        };
        let head: Vec<&str> = rendered.lines().take(2).map(str::trim).collect();
        let head = head.join("\n") + "\n";
        let expected_path = path.with_extension("expected");
        if bless() {
            fs::write(&expected_path, &head).unwrap();
            continue;
        }
        match fs::read_to_string(&expected_path) {
            Ok(expected) if expected == head => {}
            Ok(expected) => failures.push(format!("{file_name}:\nexpected:\n{expected}got:\n{rendered}")),
            Err(_) => failures.push(format!("{file_name}: no .expected file; got:\n{rendered}")),
        }
    }
    for entry in fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|x| x == "expected") && !path.with_extension("mo").exists() {
            failures.push(format!("{}: no .mo file", path.display()));
        }
    }
    assert!(files.len() >= 25, "only {} corpus cases", files.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}


// ----- robustness ----------------------------------------------------------------------------

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let deep = |open: &str, middle: &str, close: &str, n: usize| {
        format!("{}{middle}{}", open.repeat(n), close.repeat(n))
    };
    for text in [
        deep("(", "1", ")", 100_000),
        deep("-(", "1", ")", 100_000),
        deep("f(", "1", ")", 100_000),
        deep("if a then ", "1", " else 2", 100_000),
        deep("not (", "a", ")", 100_000),
    ] {
        let d = expr_err(&text);
        assert!(d.message.contains("too deep"), "{}", d.message);
    }
    let long_sum = vec!["1"; 100_000].join(" + ");
    assert!(expr_err(&long_sum).message.contains("too deep"));
    let fine = vec!["x"; 900].join(" * ");
    expr(&fine);
    let fine = deep("(", "1", ")", MAX_NESTING - 1);
    expr(&fine);

    let nested_classes = deep("model M ", "", " end M;", 10_000);
    assert!(err(&nested_classes).message.contains("too deep"));
    let nested_modifications = format!("model M Real x{}; end M;", deep("(a", "", ")", 10_000));
    assert!(err(&nested_modifications).message.contains("too deep"));
    let nested_ifs =
        format!("model M equation {} end M;", deep("if c then ", "x = 1;", " end if;", 10_000));
    assert!(err(&nested_ifs).message.contains("too deep"));
    let nested_loops = format!(
        "function f algorithm {} end f;",
        deep("while c loop ", "x := 1;", " end while;", 10_000)
    );
    assert!(err(&nested_loops).message.contains("too deep"));
    let nested_arrays = format!("model M annotation(x = {}); end M;", deep("{", "1", "}", 10_000));
    assert!(err(&nested_arrays).message.contains("too deep"));
}

const SOUP: &[&str] = &[
    "model", "end", "M", "x", "y", "Real", "parameter", "input", "output", "equation",
    "algorithm", "initial", "if", "then", "else", "elseif", "for", "in", "loop", "while", "when",
    "connect", "der", "time", "annotation", "extends", "type", "function", "record", "package",
    "block", "within", "final", "partial", "protected", "public", "and", "or", "not", "true",
    "(", ")", "[", "]", "{", "}", ",", ";", ".", ":", "=", ":=", "==", "<>", "<", "<=", "+", "-",
    "*", "/", "^", ".*", "1", "2.5", "1e3", "1e", ".5", "\"s\"", "\"open", "'q'", "/*", "*/",
    "// c\n", "\n", "@", "\u{e9}", "return", "break", "import", "flow", "each", "redeclare",
];

#[test]
fn token_soups_never_panic() {
    let mut rng = XorShift(0x2545_f491_4f6c_dd1d);
    let mut parsed = 0;
    for round in 0..4000 {
        let len = 1 + rng.below(60);
        let mut text = String::new();
        if round % 2 == 0 {
            text += "model M ";
        }
        for _ in 0..len {
            text += rng.pick(SOUP);
            if rng.below(4) != 0 {
                text += " ";
            }
        }
        if round % 2 == 0 {
            text += " end M;";
        }
        let file = source(&text);
        match parse(&file) {
            Ok(_) => parsed += 1,
            Err(d) => {
                let rendered = d.render(&file);
                assert!(rendered.starts_with("error: "), "{rendered}");
            }
        }
        if let Err(d) = parse_expression(&file) {
            d.render(&file);
        }
    }
    // Nearly every soup is broken; the point is that none panics.
    assert!(parsed < 4000);
}

#[test]
fn mutated_fixtures_never_panic() {
    let mut rng = XorShift(0xdead_beef_cafe_f00d);
    let texts: Vec<String> = mo_files(&fixtures_dir())
        .iter()
        .map(|p| fs::read_to_string(p).unwrap())
        .collect();
    for _ in 0..3000 {
        let mut chars: Vec<char> = texts[rng.below(texts.len())].chars().collect();
        for _ in 0..1 + rng.below(4) {
            if chars.is_empty() {
                break;
            }
            let at = rng.below(chars.len());
            match rng.below(4) {
                0 => {
                    chars.remove(at);
                }
                1 => {
                    let token: Vec<char> = rng.pick(SOUP).chars().collect();
                    chars.splice(at..at, token);
                }
                2 => {
                    let end = (at + rng.below(40)).min(chars.len());
                    chars.drain(at..end);
                }
                _ => chars.truncate(at),
            }
        }
        let text: String = chars.into_iter().collect();
        let file = source(&text);
        if let Err(d) = parse(&file) {
            d.render(&file);
        }
    }
}

#[test]
fn rendering_any_span_never_panics() {
    let file = source("a\u{e9}\n\tb\r\n\n");
    for start in 0..12 {
        for end in 0..12 {
            let d = Diagnostic::error("m", Span::new(start, end)).with_label("l");
            assert!(d.render(&file).contains('^'));
        }
    }
    let d = Diagnostic::error("m", Span::new(u32::MAX - 1, u32::MAX));
    d.render(&file);
}

#[test]
fn large_models_parse() {
    let mut text = String::from("model Big\n");
    for i in 0..20_000 {
        text += &format!("  parameter Real p{i}(unit = \"m\") = {i}.5 \"parameter {i}\";\n");
    }
    text += "equation\n";
    for i in 0..20_000 {
        text += &format!("  if p{i} > 1 then der(x{i}) = -p{i} * x{i} + sin(time); else x{i} = 0; end if;\n");
    }
    text += "end Big;\n";
    let started = std::time::Instant::now();
    let def = ok(&text);
    let ClassBody::Long { elements, equations, .. } = &def.classes[0].body else { panic!() };
    assert_eq!((elements.len(), equations.len()), (20_000, 20_000));
    // Linear time: a few megabytes parse in well under a second even unoptimised; a quadratic
    // step would take minutes.
    assert!(started.elapsed().as_secs() < 20, "{:?} for {} bytes", started.elapsed(), text.len());
}
