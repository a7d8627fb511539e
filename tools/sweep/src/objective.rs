//! `--objective` and `--constraint`: arithmetic on the characteristics of a run.
//!
//! An expression is numbers and characteristic names combined with `+ - * /` and parentheses,
//! with the usual precedence, e.g. `f1 + 10*f3` or `rms/2.5 + f2/0.08`. A constraint is
//! `EXPRESSION <= EXPRESSION` or `>=` (`<`, `>` mean the same), e.g. `f3 <= 0.12`.

use crate::study::{Characteristics, CHARACTERISTICS};

/// What an expression's names are looked up in: the characteristics of a run of the FMU, or the
/// random-road statistics of a design (crate::stationary).
pub trait Named {
    /// The names an expression may use, for messages.
    fn names() -> String;
    fn knows(name: &str) -> bool;
    fn get(&self, name: &str) -> Option<f64>;
}

impl Named for Characteristics {
    fn names() -> String {
        let names: Vec<&str> = CHARACTERISTICS.iter().map(|c| c.name).chain(["f2"]).collect();
        names.join(", ")
    }

    fn knows(name: &str) -> bool {
        Characteristics([0.0; crate::study::COUNT]).get(name).is_some()
    }

    fn get(&self, name: &str) -> Option<f64> {
        Characteristics::get(self, name)
    }
}

/// The names an expression of the FMU's characteristics may use, for messages.
pub fn names() -> String {
    Characteristics::names()
}

#[derive(Clone, Debug, PartialEq)]
enum Expression {
    Number(f64),
    /// A characteristic, by the name [`Characteristics::get`] takes.
    Name(String),
    Negative(Box<Expression>),
    Binary(char, Box<Expression>, Box<Expression>),
}

impl Expression {
    fn value<C: Named>(&self, c: &C) -> f64 {
        match self {
            Self::Number(x) => *x,
            Self::Name(name) => c.get(name).expect("names are checked when parsed"),
            Self::Negative(e) => -e.value(c),
            Self::Binary(op, a, b) => {
                let (a, b) = (a.value(c), b.value(c));
                match op {
                    '+' => a + b,
                    '-' => a - b,
                    '*' => a * b,
                    _ => a / b,
                }
            }
        }
    }

    fn uses_a_characteristic(&self) -> bool {
        let mut any = false;
        self.each_name(&mut |_| any = true);
        any
    }

    /// Calls `f` with each characteristic's name the expression uses.
    fn each_name<'a>(&'a self, f: &mut impl FnMut(&'a str)) {
        match self {
            Self::Number(_) => {}
            Self::Name(name) => f(name),
            Self::Negative(e) => e.each_name(f),
            Self::Binary(_, a, b) => {
                a.each_name(f);
                b.each_name(f);
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Number(f64),
    Name(String),
    Symbol(char),
}

fn tokens(text: &str) -> Result<Vec<Token>, String> {
    let mut tokens = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let start = i;
            while i < chars.len()
                && (chars[i].is_ascii_digit()
                    || chars[i] == '.'
                    || matches!(chars[i], 'e' | 'E')
                    || (matches!(chars[i], '+' | '-') && matches!(chars[i - 1], 'e' | 'E')))
            {
                i += 1;
            }
            let literal: String = chars[start..i].iter().collect();
            let value = literal.parse().map_err(|_| format!("\"{literal}\" is not a number"))?;
            tokens.push(Token::Number(value));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            tokens.push(Token::Name(chars[start..i].iter().collect()));
        } else if "+-*/()".contains(c) {
            tokens.push(Token::Symbol(c));
            i += 1;
        } else {
            return Err(format!("unexpected \"{c}\""));
        }
    }
    Ok(tokens)
}

/// Recursive descent over the tokens: sum := product (('+'|'-') product)*, product := unary
/// (('*'|'/') unary)*, unary := '-' unary | '+' unary | atom, atom := number | name | '(' sum ')'.
struct Parser {
    tokens: Vec<Token>,
    at: usize,
    /// Whether a name is a characteristic, and the list of them for messages.
    knows: fn(&str) -> bool,
    names: fn() -> String,
}

impl Parser {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.at)
    }

    fn take_symbol(&mut self, symbols: &str) -> Option<char> {
        match self.peek() {
            Some(Token::Symbol(c)) if symbols.contains(*c) => {
                let c = *c;
                self.at += 1;
                Some(c)
            }
            _ => None,
        }
    }

    fn sum(&mut self) -> Result<Expression, String> {
        let mut left = self.product()?;
        while let Some(op) = self.take_symbol("+-") {
            left = Expression::Binary(op, Box::new(left), Box::new(self.product()?));
        }
        Ok(left)
    }

    fn product(&mut self) -> Result<Expression, String> {
        let mut left = self.unary()?;
        while let Some(op) = self.take_symbol("*/") {
            left = Expression::Binary(op, Box::new(left), Box::new(self.unary()?));
        }
        Ok(left)
    }

    fn unary(&mut self) -> Result<Expression, String> {
        match self.take_symbol("+-") {
            Some('-') => Ok(Expression::Negative(Box::new(self.unary()?))),
            Some(_) => self.unary(),
            None => self.atom(),
        }
    }

    fn atom(&mut self) -> Result<Expression, String> {
        let token = self.peek().cloned().ok_or("it ends where a number or a name should follow")?;
        self.at += 1;
        match token {
            Token::Number(x) => Ok(Expression::Number(x)),
            Token::Name(name) if (self.knows)(&name) => Ok(Expression::Name(name)),
            Token::Name(name) => {
                Err(format!("unknown characteristic \"{name}\"; the characteristics are {}", (self.names)()))
            }
            Token::Symbol('(') => {
                let inner = self.sum()?;
                self.take_symbol(")").ok_or("a \"(\" is not closed")?;
                Ok(inner)
            }
            Token::Symbol(c) => Err(format!("unexpected \"{c}\"")),
        }
    }
}

fn parse_expression<C: Named>(text: &str) -> Result<Expression, String> {
    let mut parser = Parser { tokens: tokens(text)?, at: 0, knows: C::knows, names: C::names };
    if parser.tokens.is_empty() {
        return Err("it is empty".into());
    }
    let expression = parser.sum()?;
    match parser.peek() {
        None => Ok(expression),
        Some(Token::Symbol(c)) => Err(format!("unexpected \"{c}\"")),
        Some(Token::Number(x)) => Err(format!("unexpected number {x} (an operator is missing)")),
        Some(Token::Name(name)) => Err(format!("unexpected \"{name}\" (an operator is missing)")),
    }
}

/// What is minimised.
#[derive(Clone, Debug, PartialEq)]
pub struct Objective {
    pub text: String,
    expression: Expression,
}

impl Objective {
    /// Of the FMU's characteristics.
    pub fn parse(text: &str) -> Result<Self, String> {
        Self::parse_for::<Characteristics>(text)
    }

    /// Of `C`'s names.
    pub fn parse_for<C: Named>(text: &str) -> Result<Self, String> {
        let expression = parse_expression::<C>(text).map_err(|e| format!("--objective \"{text}\": {e}"))?;
        if !expression.uses_a_characteristic() {
            return Err(format!(
                "--objective \"{text}\": it uses no characteristic ({}), so nothing to optimise",
                C::names()
            ));
        }
        Ok(Self { text: text.trim().to_string(), expression })
    }

    pub fn value<C: Named>(&self, c: &C) -> f64 {
        self.expression.value(c)
    }
}

/// `left <= right`, or `>=` (kept as `right <= left`).
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    pub text: String,
    below: Expression,
    above: Expression,
}

impl Constraint {
    /// Of the FMU's characteristics.
    pub fn parse(text: &str) -> Result<Self, String> {
        Self::parse_for::<Characteristics>(text)
    }

    /// Of `C`'s names.
    pub fn parse_for<C: Named>(text: &str) -> Result<Self, String> {
        let fail = |e: String| format!("--constraint \"{text}\": {e}");
        let relations = [("<=", false), (">=", true), ("<", false), (">", true)];
        let (position, relation, flipped) = relations
            .iter()
            .find_map(|&(symbol, flipped)| text.find(symbol).map(|p| (p, symbol, flipped)))
            .ok_or_else(|| fail("expected EXPRESSION <= VALUE or EXPRESSION >= VALUE, e.g. f3<=0.12".into()))?;
        let (left, right) = (&text[..position], &text[position + relation.len()..]);
        if right.contains(['<', '>']) {
            return Err(fail("one relation (<= or >=) per constraint".into()));
        }
        let (left, right) = (parse_expression::<C>(left).map_err(fail)?, parse_expression::<C>(right).map_err(fail)?);
        if !left.uses_a_characteristic() && !right.uses_a_characteristic() {
            return Err(fail(format!("it uses no characteristic ({})", C::names())));
        }
        let (below, above) = if flipped { (right, left) } else { (left, right) };
        Ok(Self { text: text.trim().to_string(), below, above })
    }

    /// How far the constraint is broken: 0 where it holds, else the excess relative to the size of
    /// the bound (the side without a characteristic, or the larger side if both have one; absolute
    /// for a bound of 0), so that constraints in different units add up.
    pub fn violation<C: Named>(&self, c: &C) -> f64 {
        let (below, above) = (self.below.value(c), self.above.value(c));
        let excess = below - above;
        if excess.is_nan() {
            return f64::INFINITY;
        }
        if excess <= 0.0 {
            return 0.0;
        }
        let scale = match (self.below.uses_a_characteristic(), self.above.uses_a_characteristic()) {
            (true, false) => above.abs(),
            (false, true) => below.abs(),
            _ => below.abs().max(above.abs()),
        };
        if scale == 0.0 {
            excess
        } else {
            excess / scale
        }
    }
}

/// An objective with its constraints.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    pub objective: Objective,
    pub constraints: Vec<Constraint>,
}

/// What every infeasible design costs at least: above any objective a design can have, so that
/// each infeasible design ranks below each feasible one.
pub const INFEASIBLE: f64 = 1e100;

impl Problem {
    /// The characteristics' names the objective and the constraints use, each once.
    pub fn names(&self) -> Vec<&str> {
        let mut names = Vec::new();
        let mut add = |name| {
            if !names.contains(&name) {
                names.push(name);
            }
        };
        self.objective.expression.each_name(&mut add);
        for constraint in &self.constraints {
            constraint.below.each_name(&mut add);
            constraint.above.each_name(&mut add);
        }
        names
    }

    /// The sum of the constraints' violations (0: feasible).
    pub fn violation<C: Named>(&self, c: &C) -> f64 {
        self.constraints.iter().map(|constraint| constraint.violation(c)).sum()
    }

    /// The number the optimiser minimises, a ranking by the feasibility rules: a feasible design
    /// by its objective, an infeasible one by [`INFEASIBLE`] × (1 + its violation), so that any
    /// feasible design beats any infeasible one and a smaller violation beats a larger one. The
    /// optimisers compare costs and never weigh a penalty against the objective, so the optimum
    /// found satisfies every constraint exactly, if any design tried does.
    pub fn cost<C: Named>(&self, c: &C) -> f64 {
        let violation = self.violation(c);
        let objective = self.objective.value(c);
        if violation == 0.0 && objective.is_finite() {
            objective
        } else {
            INFEASIBLE * (1.0 + violation.min(1e100))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f1 = 6, f2l = 0.08, f2r = 0.06, f3 = 0.1, f4 = 0.09, rms = 2.
    const RUN: Characteristics = Characteristics([6.0, 0.08, 0.06, 0.1, 0.09, 2.0, 1.5, 2.5, 3.0]);

    fn value(text: &str) -> f64 {
        Objective::parse(text).unwrap_or_else(|e| panic!("{e}")).value(&RUN)
    }

    #[test]
    fn expressions_follow_the_usual_precedence() {
        assert_eq!(value("f1+10*f3"), 7.0);
        assert_eq!(value(" f1 + 10 * f3 "), 7.0);
        assert_eq!(value("(f1+f4)*2 - rms/4"), (6.0 + 0.09) * 2.0 - 0.5);
        assert_eq!(value("-f1 + 1e1*f2"), -6.0 + 0.8);
        assert_eq!(value("f2l - f2r"), 0.08 - 0.06);
        assert_eq!(value("max_f1 + rms_zv_ddot"), 8.0);
        assert_eq!(value("2.5e-1*f1"), 1.5);
        assert_eq!(value("f1/2/3"), 1.0);
        assert_eq!(value("--f1"), 6.0);
    }

    #[test]
    fn malformed_objectives_are_refused_with_what_is_wrong() {
        let cases = [
            ("", "it is empty"),
            ("f1+", "it ends where a number or a name should follow"),
            ("f1 f3", "unexpected \"f3\" (an operator is missing)"),
            ("f1 2", "unexpected number 2 (an operator is missing)"),
            ("(f1+f3", "a \"(\" is not closed"),
            ("f1)", "unexpected \")\""),
            (
                "f9*2",
                "unknown characteristic \"f9\"; the characteristics are f1, f2l, f2r, f3, f4, rms, aw, mtvv, vdv, f2",
            ),
            ("k+f1", "unknown characteristic \"k\""),
            ("f1 % 2", "unexpected \"%\""),
            ("1.2.3*f1", "\"1.2.3\" is not a number"),
            ("3*4", "it uses no characteristic"),
        ];
        for (text, message) in cases {
            let error = Objective::parse(text).expect_err(text);
            assert!(error.starts_with(&format!("--objective \"{text}\": ")), "{error}");
            assert!(error.contains(message), "{text}: expected {message:?} in {error:?}");
        }
    }

    #[test]
    fn constraints_measure_their_relative_violation() {
        let holds = Constraint::parse("f3<=0.12").unwrap();
        assert_eq!(holds.violation(&RUN), 0.0);
        let broken = Constraint::parse("f3 <= 0.08").unwrap();
        assert!((broken.violation(&RUN) - 0.25).abs() < 1e-12);
        let above = Constraint::parse("f4 >= 0.1").unwrap();
        assert!((above.violation(&RUN) - 0.1).abs() < 1e-12);
        assert_eq!(Constraint::parse("0.1 > f4").unwrap().violation(&RUN), 0.0);
        assert_eq!(Constraint::parse("f2l - f2r <= 0").unwrap().violation(&RUN), 0.08 - 0.06);
        for (text, message) in [
            ("f3", "expected EXPRESSION <= VALUE"),
            ("f3 = 0.1", "expected EXPRESSION <= VALUE"),
            ("0 <= f3 <= 1", "one relation"),
            ("f3 <= ", "it is empty"),
            ("1 <= 2", "it uses no characteristic"),
            ("f7 <= 2", "unknown characteristic \"f7\""),
        ] {
            let error = Constraint::parse(text).expect_err(text);
            assert!(error.contains(message), "{text}: expected {message:?} in {error:?}");
        }
    }

    #[test]
    fn every_feasible_design_ranks_above_every_infeasible_one() {
        let problem = Problem {
            objective: Objective::parse("f1").unwrap(),
            constraints: vec![Constraint::parse("f3 <= 0.09").unwrap(), Constraint::parse("f4<=0.1").unwrap()],
        };
        let feasible = Characteristics([50.0, 0.0, 0.0, 0.05, 0.05, 0.0, 0.0, 0.0, 0.0]);
        let slightly = Characteristics([1.0, 0.0, 0.0, 0.0909, 0.05, 0.0, 0.0, 0.0, 0.0]);
        let badly = Characteristics([1.0, 0.0, 0.0, 0.2, 0.2, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(problem.cost(&feasible), 50.0);
        assert!(problem.cost(&feasible) < problem.cost(&slightly));
        assert!(problem.cost(&slightly) < problem.cost(&badly));
        assert!((problem.violation(&badly) - (0.2 / 0.09 - 1.0 + 1.0)).abs() < 1e-12);
    }
}
