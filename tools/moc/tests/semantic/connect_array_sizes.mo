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
model Bank
  Pin p[3];
  Pin n[3];
equation
  for k in 1:3 loop
    p[k].v - n[k].v = p[k].i;
    p[k].i + n[k].i = 0;
  end for;
end Bank;
model M
  Bank a;
  Bank b;
  Pin q[2];
equation
  connect(a.n, q);
end M;
