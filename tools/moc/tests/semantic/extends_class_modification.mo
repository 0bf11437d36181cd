model Rubber
  parameter Real c = 1;
end Rubber;
model Mount
  Rubber r;
end Mount;
model B6
  extends Mount(Rubber(c = 5000));
  Real x;
equation
  x = r.c;
end B6;
