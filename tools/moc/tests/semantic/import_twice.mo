package P
  constant Real x = 1;
end P;
package Q
  constant Real x = 2;
end Q;
model M
  import P;
  import P = Q;
  Real y = P.x;
end M;
