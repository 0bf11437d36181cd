connector Pin
  Real v;
  flow Real i;
end Pin;
model R
  Pin p;
  Pin n;
equation
  p.v - n.v = p.i;
  p.i + n.i = 0;
end R;
model G
  Pin p;
equation
  p.v = 0;
end G;
model M
  R r[3];
  G g;
equation
  for k in 1:3 loop
    connect(r[k].n, r[k + 1].p);
  end for;
  connect(r[1].p, g.p);
end M;
