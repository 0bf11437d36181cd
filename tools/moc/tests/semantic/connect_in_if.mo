model M
  connector C
    Real e;
    flow Real f;
  end C;
  C c1;
  C c2;
equation
  if time > 1 then
    connect(c1, c2);
  end if;
end M;
