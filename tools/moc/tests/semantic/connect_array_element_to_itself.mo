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
  R r[2];
equation
  connect(r[1].p, r[1].p);
end M;
