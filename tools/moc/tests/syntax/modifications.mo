// Modifications: nested, final, with descriptions, extends with modifications.
model Modifications
  extends Base(x(start = 1, fixed = true) = 3, final k = 4) annotation(Documentation(info = "base"));
  extends Other;
  Sub s(a = 1, b(start = 2, fixed = true) = 3, final c = 4, d.e = 5 "dotted", f());
  Real w(start = -1, nominal = 1e3) = 2 "with both";
end Modifications;

// Replaceable classes and components, constraining clauses and redeclarations.
model Redeclarations
  replaceable model Body = Mass constrainedby Mass "the body";
  replaceable Mass m(mass = 2) constrainedby Mass;
  Carrier c(redeclare model Body = HeavyMass, redeclare each HeavyMass m(mass = 3));
end Redeclarations;
