// Equation sections: simple equations, if-equations, initial equations, descriptions.
model Equations
  Real x(start = 1);
  Real y;
  Real z;
  parameter Boolean on = true;
initial equation
  x = 1;
equation
  der(x) = -x "decay" annotation(__moc_note = "kept");
  if on then
    y = x;
  elseif x > 2 then
    y = 2 * x;
  else
    y = 0;
  end if;
  if time > 1 then
    z = 1;
  end if "step";
equation
  0 = y - z + x;
end Equations;
connector Pin "A connector with a potential and a flow"
  Real v;
  flow Real i;
end Pin;
connector RealInput = input Real "A causal connector";
model Hybrid "when-equations, reinit, terminate and connect"
  Pin p;
  Pin n;
  discrete Real t_hit(start = -1);
  Real h(start = 1);
  Real v;
equation
  connect(p, n) "joins the pins";
  der(h) = v;
  der(v) = -9.81;
  when {h <= 0, time > 10} then
    reinit(v, -0.8 * pre(v));
    t_hit = time;
  elsewhen time > 20 then
    t_hit = -1;
    terminate("done");
  end when;
end Hybrid;
